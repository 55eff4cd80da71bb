# Tests of the ROS node.  test_ros_messages needs no ROS master; the ros_<mode> tests start a
# real rosmaster on a free loopback port (run_ros_test.sh: modes node, nodelet, rate, reconfigure,
# target_frame, bad_clouds, restart, refusals), the node or a nodelet manager with the nodelet, and test_ros_client, which
# publishes KITTI frames as PointCloud2 and checks what comes back.
vote3deep_add_gtest(test_ros_messages SOURCES test_point_cloud2_conversion.cpp
                    test_detection_messages.cpp LIBS vote3deep_ros)

add_executable(test_ros_client test_ros_client.cpp)
target_compile_options(test_ros_client PRIVATE ${VOTE3DEEP_WARNINGS})
target_compile_definitions(test_ros_client PRIVATE VOTE3DEEP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(test_ros_client PRIVATE vote3deep_ros GTest::gtest)

foreach(mode node nodelet rate reconfigure target_frame bad_clouds restart refusals)
  add_test(NAME ros_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_ros_test.sh ${mode}
                   $<TARGET_FILE:vote3deep_ros_node> $<TARGET_FILE:test_ros_client>
                   ${CMAKE_CURRENT_BINARY_DIR}/../package ${PROJECT_SOURCE_DIR}/data/models)
  # Bounded: the script's own limits end it well before (rosmaster, node and client).
  set_tests_properties(ros_${mode} PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
endforeach()

# The README's ROS lines as written (issue 36 item 2), the bag workflow and the RViz screenshot
# (issue 36 item 3): run_ros_workflow_test.sh.
foreach(mode readme bag rviz)
  add_test(NAME ros_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_ros_workflow_test.sh ${mode}
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   $<TARGET_FILE:vote3deep_ros_play> $<TARGET_FILE:test_ros_client>)
  set_tests_properties(ros_${mode} PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
endforeach()
