# examples/header_examples: every \code example of the installed headers, as written, run on one
# cloud against an installed pcl_vote3deep (tests install_tree_examples and
# snippets_match_examples).
cmake_minimum_required(VERSION 3.16)
project(header_examples CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_vote3deep REQUIRED)
add_executable(header_examples main.cpp)
target_link_libraries(header_examples PRIVATE pcl_vote3deep::pcl_vote3deep)
