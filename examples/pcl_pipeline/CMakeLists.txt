# examples/pcl_pipeline: an outside project that chains ordinary PCL filters with the Vote3Deep
# detector and cuts every detected object out of the cloud -- what a PCL user copies into a
# pipeline.  Build it against an installed pcl_vote3deep:
#   cmake -S examples/pcl_pipeline -B build-example -DCMAKE_PREFIX_PATH=/opt/vote3deep
#   cmake --build build-example
#   build-example/pcl_pipeline cloud.pcd /opt/vote3deep/share/pcl_vote3deep/models out/
cmake_minimum_required(VERSION 3.16)
project(pcl_pipeline LANGUAGES C CXX)  # C: Debian's PCLConfig pulls in VTK, whose MPI target needs it
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_vote3deep REQUIRED)
add_executable(pcl_pipeline main.cpp)
target_link_libraries(pcl_pipeline PRIVATE pcl_vote3deep::pcl_vote3deep)
