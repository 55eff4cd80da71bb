# Installs the project into a scratch prefix (once, a ctest fixture), then configures, builds and
# runs outside projects against that install tree with find_package(pcl_vote3deep): a minimal
# consumer, and examples/pcl_pipeline (PCL filters + Vote3DeepDetector + ExtractIndices).
set(V3D_INSTALL_PREFIX ${PROJECT_BINARY_DIR}/install_test_prefix)
add_test(NAME install_tree
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${V3D_INSTALL_PREFIX}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install.cmake)
set_tests_properties(install_tree PROPERTIES TIMEOUT 300 FIXTURES_SETUP v3d_install)

add_test(NAME install_tree_consumer
  COMMAND ${CMAKE_COMMAND}
    -DPREFIX=${V3D_INSTALL_PREFIX}
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${PROJECT_BINARY_DIR}/install_test_consumer
    -DRUN_ARGS=${PROJECT_SOURCE_DIR}/data/kitti_sample
    -DEXE=consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(install_tree_consumer PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED v3d_install)

add_test(NAME example_pcl_pipeline
  COMMAND ${CMAKE_COMMAND}
    -DPREFIX=${V3D_INSTALL_PREFIX}
    -DCONSUMER_SRC=${PROJECT_SOURCE_DIR}/examples/pcl_pipeline
    -DCONSUMER_BUILD=${PROJECT_BINARY_DIR}/example_pcl_pipeline
    "-DRUN_ARGS=${PROJECT_SOURCE_DIR}/data/kitti_sample/velodyne/000000.bin;${V3D_INSTALL_PREFIX}/share/pcl_vote3deep/models;${PROJECT_BINARY_DIR}/example_pcl_pipeline/objects"
    -DEXE=pcl_pipeline
    -DEXPECT_REGEX=detections
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(example_pcl_pipeline PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED v3d_install)

# The README's library snippet (examples/detect_library) against the install tree.
add_test(NAME example_detect_library
  COMMAND ${CMAKE_COMMAND}
    -DPREFIX=${V3D_INSTALL_PREFIX}
    -DCONSUMER_SRC=${PROJECT_SOURCE_DIR}/examples/detect_library
    -DCONSUMER_BUILD=${PROJECT_BINARY_DIR}/example_detect_library
    -DRUN_ARGS=${PROJECT_SOURCE_DIR}/data/kitti_sample/velodyne/000000.bin
    -DEXE=detect_library
    "-DEXPECT_REGEX=^models ${V3D_INSTALL_PREFIX}/share/pcl_vote3deep/models\n(Pedestrian|Car|Cyclist) -?[0-9.e-]+ at .* yaw .*\n[1-9][0-9]* detections\n$"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(example_detect_library PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED v3d_install)

# The header's \code examples, as examples/header_examples runs them, against the install tree
# (a project(x CXX) consumer: the package config enables C for PCL's VTK itself).
add_test(NAME install_tree_header_examples
  COMMAND ${CMAKE_COMMAND}
    -DPREFIX=${V3D_INSTALL_PREFIX}
    -DCONSUMER_SRC=${PROJECT_SOURCE_DIR}/examples/header_examples
    -DCONSUMER_BUILD=${PROJECT_BINARY_DIR}/example_header_examples
    "-DRUN_ARGS=${PROJECT_SOURCE_DIR}/data/kitti_sample/velodyne/000000.bin;${PROJECT_SOURCE_DIR}/data/kitti_sample/calib/000000.txt"
    -DEXE=header_examples
    "-DEXPECT_REGEX=bundledModelDirectory: ${V3D_INSTALL_PREFIX}/share/pcl_vote3deep/models: Car\nVote3DeepDetector: [0-9]+ detections at 2 orientations\nCameraFrustumFilter: [1-9][0-9]* of [1-9][0-9]* points in view, [0-9]+ of [0-9]+ detections in the image\nVoxelFeatureEstimation: [1-9]"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(install_tree_header_examples PROPERTIES TIMEOUT 600
                     FIXTURES_REQUIRED v3d_install)

# Every \code example of include/ and every doc snippet marked <!-- tested: FILE --> is the text
# of a program under examples/ (which the tests here build and run).
add_test(NAME snippets_match_examples
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.cmake)

# The Debian package: built from this tree, unpacked, consumed by CMake and pkg-config.
find_program(V3D_DPKG_DEB dpkg-deb)
find_program(V3D_PKG_CONFIG pkg-config)
find_program(V3D_READELF readelf)
if(V3D_DPKG_DEB AND V3D_PKG_CONFIG AND V3D_READELF AND BUILD_SHARED_LIBS)
  add_test(NAME deb_package
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSCRATCH=${PROJECT_BINARY_DIR}/deb_test -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DCLOUD=${PROJECT_SOURCE_DIR}/data/kitti_sample/velodyne/000000.bin
      -DVERSION=${PROJECT_VERSION}
      -DSOVERSION=${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
      -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
      "-DPYTHON=$<$<TARGET_EXISTS:vote3deep_python>:${VOTE3DEEP_PYTHON_EXECUTABLE}>"
      -DPYTHONDIR=${VOTE3DEEP_INSTALL_PYTHONDIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_deb_test.cmake)
  set_tests_properties(deb_package PROPERTIES TIMEOUT 1200)
endif()

# Every installed header compiles on its own against the install tree, and exactly the public
# headers (cmake/Vote3DeepPublicHeaders.cmake) are installed.
string(REPLACE ";" "," V3D_PUBLIC_HEADERS_CSV "${VOTE3DEEP_PUBLIC_HEADERS}")
add_test(NAME install_headers_compile_alone
  COMMAND ${CMAKE_COMMAND}
    -DPREFIX=${V3D_INSTALL_PREFIX}
    -DPROJECT_DIR=${PROJECT_BINARY_DIR}/install_test_headers
    -DEXPECTED=${V3D_PUBLIC_HEADERS_CSV}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_header_test.cmake)
set_tests_properties(install_headers_compile_alone PROPERTIES TIMEOUT 900
                     FIXTURES_REQUIRED v3d_install)
