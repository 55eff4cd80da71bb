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
