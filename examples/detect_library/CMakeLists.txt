# examples/detect_library: the library snippet of the README as a program -- the bundled models,
# found by the library, run on one cloud with their own settings.  Built against an installed
# pcl_vote3deep (tests install_tree_examples and deb_package do):
#   cmake -S examples/detect_library -B build-example -DCMAKE_PREFIX_PATH=/opt/vote3deep
#   cmake --build build-example
#   build-example/detect_library cloud.pcd
cmake_minimum_required(VERSION 3.16)
project(detect_library CXX)  # CXX alone: the package config enables C for PCL's VTK itself
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_vote3deep REQUIRED)
message(STATUS "bundled models: ${pcl_vote3deep_MODEL_DIR}")
add_executable(detect_library main.cpp)
target_link_libraries(detect_library PRIVATE pcl_vote3deep::pcl_vote3deep)
