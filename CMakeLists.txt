cmake_minimum_required(VERSION 3.16)
# C is needed: Debian's PCLConfig.cmake pulls in VTK, whose MPI target enables the C language.
project(pcl_vote3deep VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ccache, when installed (scripts/setup.sh installs it): rebuilds of a fresh clone or another
# worktree reuse objects, since paths under the source tree are hashed relative to it.
find_program(VOTE3DEEP_CCACHE ccache)
if(VOTE3DEEP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} ${VOTE3DEEP_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} ${VOTE3DEEP_CCACHE})
endif()
# Debian's multiarch library folder (lib/x86_64-linux-gnu) for every prefix, not only /usr as
# GNUInstallDirs does: the Debian packages are made from this tree (CPack, prefix /usr), and
# Debian's loader searches <prefix>/lib/<triplet> for /usr/local too.
if(NOT DEFINED CMAKE_INSTALL_LIBDIR AND CMAKE_LIBRARY_ARCHITECTURE AND EXISTS /etc/debian_version)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE} CACHE PATH
      "Object code libraries (lib/<multiarch triplet> on Debian)")
endif()
include(GNUInstallDirs)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
# Installed apps find the installed libraries (and the private ones, training) wherever the
# prefix is.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}"
                        "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}/pcl_vote3deep")
# The bundled models' install folder (bundledModelDirectory(), pcl_vote3deep_MODEL_DIR).
set(VOTE3DEEP_INSTALL_MODELDIR ${CMAKE_INSTALL_DATADIR}/pcl_vote3deep/models)
# The Python package's install folder (Debian's python3 searches /usr/lib/python3/dist-packages).
set(VOTE3DEEP_INSTALL_PYTHONDIR lib/python3/dist-packages CACHE STRING
    "Install folder of the Python package pcl_vote3deep, relative to the prefix")

option(VOTE3DEEP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VOTE3DEEP_BUILD_APPS "Build the command-line apps" ON)
option(VOTE3DEEP_BUILD_BENCHMARKS "Build the benchmarks" ON)
set(VOTE3DEEP_SKIP_MODULES "" CACHE STRING "Modules (and their tests) not to configure, e.g. simulation;evaluation")
option(VOTE3DEEP_WITH_MPI "Build the MPI parts (distributed training) when OpenMPI is found" ON)
option(VOTE3DEEP_WITH_ROS "Build the ROS 1 node (ros/) when ROS 1 is found" ON)
option(VOTE3DEEP_WITH_PYTHON "Build the Python package (python/) when pybind11 is found" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Vote3DeepHelpers)
include(Vote3DeepPublicHeaders)  # before test/install, which checks the list

# ---- dependencies -----------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters search kdtree sample_consensus segmentation)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of model files
find_package(embree 3 QUIET)
if(VOTE3DEEP_WITH_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
endif()

# ---- libraries (one per module, like PCL's pcl_common, pcl_io, ...) ----------
# Data flows one way (docs/architecture.md, "Module order"; the test module_order checks the
# links against it): common -> geometry -> engine -> io -> features -> detection -> kitti -> render ->
# evaluation -> simulation -> realism -> training.  Each module owns its subdirectory.
# Order matters: a module may only link the ones before it.
foreach(module common geometry engine io features detection kitti render evaluation simulation realism training)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt
     AND NOT module IN_LIST VOTE3DEEP_SKIP_MODULES)
    add_subdirectory(src/${module})
  endif()
endforeach()

# The umbrella target consumers link: pcl_vote3deep::pcl_vote3deep (the public modules; the
# apps add the private ones, VOTE3DEEP_PRIVATE_MODULE_TARGETS).
add_library(pcl_vote3deep INTERFACE)
target_link_libraries(pcl_vote3deep INTERFACE ${VOTE3DEEP_MODULE_TARGETS})
install(TARGETS pcl_vote3deep EXPORT pcl_vote3deepTargets COMPONENT dev)

if(VOTE3DEEP_BUILD_APPS OR VOTE3DEEP_BUILD_BENCHMARKS)
  add_subdirectory(apps/common)  # what apps and benchmarks share (static, not installed)
endif()
if(VOTE3DEEP_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(VOTE3DEEP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(VOTE3DEEP_WITH_ROS AND VOTE3DEEP_BUILD_APPS)
  add_subdirectory(ros)
endif()
if(VOTE3DEEP_WITH_PYTHON AND VOTE3DEEP_BUILD_APPS)
  add_subdirectory(python)
endif()
if(VOTE3DEEP_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  add_subdirectory(bench)
endif()
if(VOTE3DEEP_BUILD_TESTS)
  add_subdirectory(test)
endif()

# ---- install & package config -------------------------------------------------
# Components (one Debian package each, cmake/Vote3DeepPackaging.cmake): runtime (libraries,
# models), dev (headers, CMake and pkg-config files), tools (apps, private libraries), ros,
# python.
foreach(header ${VOTE3DEEP_PUBLIC_HEADERS})
  get_filename_component(header_dir ${header} DIRECTORY)
  install(FILES include/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${header_dir}
          COMPONENT dev)
endforeach()
# The bundled models, found by bundledModelDirectory() next to the installed library.
install(DIRECTORY data/models/ DESTINATION ${VOTE3DEEP_INSTALL_MODELDIR} COMPONENT runtime
        FILES_MATCHING PATTERN "*.v3dmodel" PATTERN "*.md")
install(EXPORT pcl_vote3deepTargets NAMESPACE pcl_vote3deep::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_vote3deep COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/pcl_vote3deepConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_vote3deepConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_vote3deep
  PATH_VARS VOTE3DEEP_INSTALL_MODELDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_vote3deepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_vote3deepConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/pcl_vote3deepConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_vote3deep COMPONENT dev)

# ---- pkg-config file, Debian package (cpack -G DEB) ---------------------------------
include(Vote3DeepPackaging)
