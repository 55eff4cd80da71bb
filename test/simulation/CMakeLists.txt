# Simulation tests: every test_*.cpp in this folder joins the one test_simulation executable.
if(NOT TARGET pcl_vote3deep_simulation)
  return()
endif()
file(GLOB VOTE3DEEP_SIMULATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
vote3deep_add_gtest(test_simulation
  SOURCES ${VOTE3DEEP_SIMULATION_TESTS}
  LIBS pcl_vote3deep_simulation pcl_vote3deep_realism pcl_vote3deep_evaluation pcl_vote3deep_io)

# The app reports a bad --config clearly and exits non-zero.
if(TARGET vote3deep_simulate)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_simulation_config.json "{\"scene\": {\"nonsense\": 1}}")
  vote3deep_add_app_test(NAME vote3deep_simulate_bad_config EXPECT fail
    COMMAND vote3deep_simulate --out ${CMAKE_CURRENT_BINARY_DIR}/bad_config_out --frames 1
            --config ${CMAKE_CURRENT_BINARY_DIR}/bad_simulation_config.json
    REGEX "error: .*bad_simulation_config.json: SimulationConfig: unknown key 'scene.nonsense'")
  vote3deep_add_app_test(NAME vote3deep_simulate_bad_background EXPECT fail
    COMMAND vote3deep_simulate --out ${CMAKE_CURRENT_BINARY_DIR}/bad_background_out --frames 1
            --background ${CMAKE_CURRENT_BINARY_DIR}/no_such_folder
    REGEX "no_such_folder")
  vote3deep_add_app_test(NAME vote3deep_simulate_bank_scans_need_semantic_kitti EXPECT 2
    COMMAND vote3deep_simulate --out ${CMAKE_CURRENT_BINARY_DIR}/bank_scans_out --frames 1
            --object-bank ${PROJECT_SOURCE_DIR}/data/kitti_sample --bank-scans a_000000
    REGEX "usage error: --bank-scans needs a SemanticKITTI --object-bank folder")
endif()

# vote3deep_realism: the real-vs-real comparison prints the whole table; bad folders and a missing
# second folder are clear errors with a non-zero exit.
if(TARGET vote3deep_realism)
  vote3deep_add_app_test(NAME vote3deep_realism_real_vs_real EXPECT pass
    COMMAND vote3deep_realism ${PROJECT_SOURCE_DIR}/data/kitti_sample
            ${PROJECT_SOURCE_DIR}/data/kitti_extra --json ${CMAKE_CURRENT_BINARY_DIR}/realism.json
    REGEX "occupied 0.2 m cells per frame .*logistic-regression AUC, one set vs the other"
    OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/realism.json)
  vote3deep_add_app_test(NAME vote3deep_realism_missing_folder EXPECT fail
    COMMAND vote3deep_realism ${CMAKE_CURRENT_BINARY_DIR}/no_such_folder
            ${PROJECT_SOURCE_DIR}/data/kitti_sample
    REGEX "vote3deep_realism: error: .*no_such_folder")
  vote3deep_add_app_test(NAME vote3deep_realism_one_folder EXPECT 2
    COMMAND vote3deep_realism ${PROJECT_SOURCE_DIR}/data/kitti_sample
    REGEX "usage error: two folders needed")
  vote3deep_add_app_test(NAME vote3deep_realism_objects_by_range EXPECT pass
    COMMAND vote3deep_realism ${PROJECT_SOURCE_DIR}/data/kitti_extra
            ${PROJECT_SOURCE_DIR}/data/kitti_extra2 --objects-by-range Car --range-edges 0,20,40
    REGEX "Car labels of .*kitti_extra2 by range:.*[|] 40[+] m [|]")
  vote3deep_add_app_test(NAME vote3deep_realism_bad_range_edges EXPECT 2
    COMMAND vote3deep_realism ${PROJECT_SOURCE_DIR}/data/kitti_extra
            ${PROJECT_SOURCE_DIR}/data/kitti_extra2 --objects-by-range Car --range-edges 20,10
    REGEX "usage error: --range-edges: edges must ascend")
endif()

if(TARGET vote3deep_semantic_kitti)
  vote3deep_add_app_test(NAME vote3deep_semantic_kitti_not_a_folder EXPECT fail
    COMMAND vote3deep_semantic_kitti ${PROJECT_SOURCE_DIR}/data/kitti_sample
    REGEX "vote3deep_semantic_kitti: error: .*kitti_sample: is no SemanticKITTI folder \\(needs velodyne/ and labels/\\)")
  vote3deep_add_app_test(NAME vote3deep_semantic_kitti_bad_edges EXPECT 2
    COMMAND vote3deep_semantic_kitti ${PROJECT_SOURCE_DIR}/data/kitti_sample --range-edges 40,20
    REGEX "usage error: --range-edges must rise")
  vote3deep_add_app_test(NAME vote3deep_semantic_kitti_box_errors_need_judge EXPECT 2
    COMMAND vote3deep_semantic_kitti ${PROJECT_SOURCE_DIR}/data/kitti_sample --box-errors
    REGEX "usage error: --box-errors needs --judge RESULTS")
endif()
