# A tiny outside project that uses an installed pcl_vote3deep, as a user's PCL project would.
cmake_minimum_required(VERSION 3.16)
project(vote3deep_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_vote3deep REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pcl_vote3deep::pcl_vote3deep)
