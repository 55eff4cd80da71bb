# Tests of the ROS node.  test_ros_messages needs no ROS master; the ros_node and ros_nodelet
# tests start a real rosmaster on a free loopback port (run_ros_test.sh), the node or a nodelet
# manager with the nodelet, and test_ros_client, which publishes a KITTI frame as PointCloud2
# and compares what comes back with the library's detections on the same cloud.
vote3deep_add_gtest(test_ros_messages SOURCES test_point_cloud2_conversion.cpp
                    test_detection_messages.cpp LIBS vote3deep_ros)

add_executable(test_ros_client test_ros_client.cpp)
target_compile_options(test_ros_client PRIVATE ${VOTE3DEEP_WARNINGS})
target_compile_definitions(test_ros_client PRIVATE VOTE3DEEP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(test_ros_client PRIVATE vote3deep_ros GTest::gtest)

foreach(mode node nodelet)
  add_test(NAME ros_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_ros_test.sh ${mode}
                   $<TARGET_FILE:vote3deep_ros_node> $<TARGET_FILE:test_ros_client>
                   ${CMAKE_CURRENT_BINARY_DIR}/../package ${PROJECT_SOURCE_DIR}/data/models)
  # Bounded: the script's own limits end it well before (rosmaster, node and client).
  set_tests_properties(ros_${mode} PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
endforeach()
