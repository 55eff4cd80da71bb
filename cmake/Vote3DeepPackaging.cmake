# Packaging: the pkg-config file, the umbrella library and the Debian packages.
#
# pcl_vote3deep.pc: `Libs` is the umbrella alone (-lpcl_vote3deep: libpcl_vote3deep.so, a GNU ld
# script naming the module libraries AS_NEEDED, as libc.so names libc.so.6), Requires is what
# the public headers' inline code links itself (pcl_common, eigen3); everything else the
# libraries need is Requires.private / Libs.private (static linking only).
#
# `cpack -G DEB` in the build folder: one package per install component, each installable alone
# with only what it needs (docs/install.md):
#   runtime -> libpcl-vote3deep0.1        the public libraries (versioned SONAMEs) and models
#   dev     -> libpcl-vote3deep-dev       headers, the umbrella, CMake and pkg-config files
#   tools   -> pcl-vote3deep-tools        the vote3deep_* apps and their private training library
#   ros     -> pcl-vote3deep-ros          the ROS 1 node and nodelet (when built)
#   python  -> python3-pcl-vote3deep      import pcl_vote3deep (when built)
# Run-time dependencies come from dpkg-shlibdeps (the packages of the libraries each links);
# the packages' dependencies on each other are exact versions.  Test: deb_package (test/install).

# ---- the umbrella library and pkg-config ------------------------------------------------------
file(RELATIVE_PATH VOTE3DEEP_PC_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig
     ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" VOTE3DEEP_PC_PREFIX "${VOTE3DEEP_PC_PREFIX}")
set(VOTE3DEEP_PC_LIBS_PRIVATE "")
foreach(tgt IN LISTS VOTE3DEEP_MODULE_TARGETS)  # a module links the ones before it: reversed
  get_target_property(_type ${tgt} TYPE)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")  # header-only modules (common) have no library
    set(VOTE3DEEP_PC_LIBS_PRIVATE "-l${tgt} ${VOTE3DEEP_PC_LIBS_PRIVATE}")
  endif()
endforeach()
string(STRIP "${VOTE3DEEP_PC_LIBS_PRIVATE}" VOTE3DEEP_PC_LIBS_PRIVATE)
configure_file(${CMAKE_CURRENT_LIST_DIR}/pcl_vote3deep.pc.in
               ${PROJECT_BINARY_DIR}/pcl_vote3deep.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pcl_vote3deep.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
if(BUILD_SHARED_LIBS)
  set(_script "/* GNU ld script: pcl_vote3deep's umbrella (pkg-config --libs pcl_vote3deep).\n   Links the module libraries a program uses. */\nINPUT(AS_NEEDED(${VOTE3DEEP_PC_LIBS_PRIVATE}))\n")
  file(WRITE ${PROJECT_BINARY_DIR}/umbrella/libpcl_vote3deep.so "${_script}")
  install(FILES ${PROJECT_BINARY_DIR}/umbrella/libpcl_vote3deep.so
          DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
endif()

# ---- Debian packages ----------------------------------------------------------------------------
set(VOTE3DEEP_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pcl-vote3deep)
set(CPACK_PACKAGE_VENDOR pcl_vote3deep)
set(CPACK_PACKAGE_CONTACT "pcl_vote3deep maintainers <pcl_vote3deep@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Vote3Deep 3D object detector for LiDAR point clouds")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # packaged binaries stripped, as Debian ships them
# dpkg-shlibdeps finds the project's own libraries in the build tree (a component's staging
# folder holds only its own files); their packages are named below instead.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "")
# Every module library's build folder, public and private (the module list is the build's own).
foreach(tgt IN LISTS VOTE3DEEP_MODULE_TARGETS VOTE3DEEP_PRIVATE_MODULE_TARGETS)
  get_target_property(_module_dir ${tgt} BINARY_DIR)
  list(APPEND CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${_module_dir})
endforeach()
# The bench's optional Open3D baseline (built where libopen3d-dev is installed).
if(TARGET vote3deep_bench_open3d)
  get_target_property(_module_dir vote3deep_bench_open3d BINARY_DIR)
  list(APPEND CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${_module_dir})
endif()

set(_runtime libpcl-vote3deep${VOTE3DEEP_SOVERSION})
set(_exact "(= ${PROJECT_VERSION})")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME ${_runtime})
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION libs)
# shlibs (packages linking the libraries depend on this one at this version) and the ldconfig
# trigger Debian's library packages carry.
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
file(WRITE ${PROJECT_BINARY_DIR}/debian/triggers "activate-noawait ldconfig\n")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/triggers)
set(CPACK_DEBIAN_ROS_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/triggers)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
    "Vote3Deep LiDAR object detector: shared libraries and models\nSparse voting convolutional networks (Vote3Deep) detecting cars, pedestrians\nand cyclists as oriented 3D boxes in point clouds: the pcl_vote3deep libraries\n(geometry, engine, io, features, detection, kitti, render, evaluation) and the\nbundled models.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libpcl-vote3deep-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_SHLIBDEPS OFF)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "${_runtime} ${_exact}, libpcl-dev (>= 1.13), libeigen3-dev (>= 3.4), nlohmann-json3-dev (>= 3.10), libboost-dev (>= 1.74), libpng-dev, zlib1g-dev")
set(CPACK_DEBIAN_DEV_DESCRIPTION
    "Vote3Deep LiDAR object detector: development files\nHeaders of the public API, the CMake package (find_package(pcl_vote3deep))\nand the pkg-config file of the pcl_vote3deep libraries.")
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME pcl-vote3deep-tools)
set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS "${_runtime} ${_exact}")
set(CPACK_DEBIAN_TOOLS_DESCRIPTION
    "Vote3Deep LiDAR object detector: command-line tools\nThe vote3deep_* apps: batch detection, evaluation (KITTI AP), training, the\nLiDAR simulator, bird's-eye views, model files.")
set(CPACK_DEBIAN_ROS_PACKAGE_NAME pcl-vote3deep-ros)
set(CPACK_DEBIAN_ROS_PACKAGE_DEPENDS "${_runtime} ${_exact}")
set(CPACK_DEBIAN_ROS_PACKAGE_RECOMMENDS "python3-roslaunch, rosout")
set(CPACK_DEBIAN_ROS_DESCRIPTION
    "Vote3Deep LiDAR object detector: ROS 1 node\nvote3deep_ros_node and the vote3deep_ros/Vote3DeepNodelet:\nsensor_msgs/PointCloud2 in, detections and RViz markers out; the launch file\nand the message definitions.")
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-pcl-vote3deep)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
if(VOTE3DEEP_PYTHON_VERSION)  # built for this python3 only (its extension suffix)
  string(REPLACE "." ";" _v "${VOTE3DEEP_PYTHON_VERSION}")
  list(GET _v 0 _major)
  list(GET _v 1 _minor)
  math(EXPR _next_minor "${_minor} + 1")
  set(_python_dep "python3 (>= ${_major}.${_minor}), python3 (<< ${_major}.${_next_minor}), ")
endif()
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "${_runtime} ${_exact}, ${_python_dep}python3-numpy")
set(CPACK_DEBIAN_PYTHON_DESCRIPTION
    "Vote3Deep LiDAR object detector: Python 3 module\nimport pcl_vote3deep: the detector on numpy arrays (boxes as structured\narrays or dicts), the cell features and the KITTI evaluator.")

set(CPACK_COMPONENTS_ALL runtime dev tools)
if(TARGET vote3deep_ros_nodelet)
  list(APPEND CPACK_COMPONENTS_ALL ros)
endif()
if(TARGET vote3deep_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
include(CPack)
