# Installs the project into a scratch prefix, then configures, builds and runs an outside
# consumer project against that install tree with find_package(pcl_vote3deep).
set(V3D_INSTALL_PREFIX ${PROJECT_BINARY_DIR}/install_test_prefix)
set(V3D_CONSUMER_BUILD ${PROJECT_BINARY_DIR}/install_test_consumer)
add_test(NAME install_tree_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${V3D_INSTALL_PREFIX}
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${V3D_CONSUMER_BUILD}
    -DDATA_DIR=${PROJECT_SOURCE_DIR}/data/kitti_sample
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(install_tree_consumer PROPERTIES TIMEOUT 600)
