# Reliability: every reader fuzzed on mutated sample files (other sensors' intensity field names
# and scales among them) in child processes under memory and time limits, the hostile-input
# defects of the io / evaluation / simulation libraries, foreign and careless input (0-255
# intensity, link loops, damaged results, crafted models), and the apps' exit codes and messages
# on bad input (apps/common/app_common.h).
vote3deep_add_gtest(test_reader_fuzz
  SOURCES test_reader_fuzz.cpp
  LIBS pcl_vote3deep_io pcl_vote3deep_engine pcl_vote3deep_evaluation pcl_vote3deep_detection
       pcl_io)
vote3deep_add_gtest(test_fuzz_careless_input
  SOURCES test_fuzz_careless_input.cpp
  LIBS pcl_vote3deep_io pcl_vote3deep_engine pcl_vote3deep_evaluation pcl_vote3deep_detection
       nlohmann_json::nlohmann_json)
vote3deep_add_gtest(test_reliability
  SOURCES test_reliability.cpp
  LIBS pcl_vote3deep_io pcl_vote3deep_kitti pcl_vote3deep_evaluation pcl_vote3deep_render pcl_io)
if(TARGET vote3deep_features AND TARGET vote3deep_bev AND TARGET vote3deep_eval
   AND TARGET vote3deep_simulate)
  vote3deep_add_gtest(test_app_reliability SOURCES test_app_reliability.cpp)
  target_compile_definitions(test_app_reliability PRIVATE
    VOTE3DEEP_FEATURES_APP="$<TARGET_FILE:vote3deep_features>"
    VOTE3DEEP_BEV_APP="$<TARGET_FILE:vote3deep_bev>"
    VOTE3DEEP_EVAL_APP="$<TARGET_FILE:vote3deep_eval>"
    VOTE3DEEP_SIMULATE_APP="$<TARGET_FILE:vote3deep_simulate>")
  add_dependencies(test_app_reliability vote3deep_features vote3deep_bev vote3deep_eval
                   vote3deep_simulate)
  if(TARGET vote3deep_bench)
    target_compile_definitions(test_app_reliability PRIVATE
      VOTE3DEEP_BENCH_APP="$<TARGET_FILE:vote3deep_bench>")
    add_dependencies(test_app_reliability vote3deep_bench)
  endif()
endif()
if(TARGET vote3deep_detect AND TARGET vote3deep_eval AND TARGET vote3deep_train)
  vote3deep_add_gtest(test_fuzz_careless_apps SOURCES test_fuzz_careless_apps.cpp LIBS pcl_vote3deep_kitti)
  target_compile_definitions(test_fuzz_careless_apps PRIVATE
    VOTE3DEEP_DETECT_APP="$<TARGET_FILE:vote3deep_detect>"
    VOTE3DEEP_EVAL_APP="$<TARGET_FILE:vote3deep_eval>"
    VOTE3DEEP_TRAIN_APP="$<TARGET_FILE:vote3deep_train>")
  add_dependencies(test_fuzz_careless_apps vote3deep_detect vote3deep_eval vote3deep_train)
endif()
# Careless input, round two (issue 37, issue 36 item 1): indices outside the cloud (and their
# fuzz), the intensity rule, class setters, one detector per thread, input checks, .bin layouts.
vote3deep_add_gtest(test_fuzz_careless_round2
  SOURCES test_fuzz_careless_round2.cpp
  LIBS pcl_vote3deep_io pcl_vote3deep_engine pcl_vote3deep_features pcl_vote3deep_detection)
if(TARGET vote3deep_detect AND TARGET vote3deep_demo AND TARGET vote3deep_train
   AND TARGET vote3deep_simulate)
  vote3deep_add_gtest(test_fuzz_careless_apps_round2 SOURCES test_fuzz_careless_apps_round2.cpp
                      LIBS pcl_vote3deep_io)
  target_compile_definitions(test_fuzz_careless_apps_round2 PRIVATE
    VOTE3DEEP_DETECT_APP="$<TARGET_FILE:vote3deep_detect>"
    VOTE3DEEP_DEMO_APP="$<TARGET_FILE:vote3deep_demo>"
    VOTE3DEEP_TRAIN_APP="$<TARGET_FILE:vote3deep_train>"
    VOTE3DEEP_SIMULATE_APP="$<TARGET_FILE:vote3deep_simulate>")
  add_dependencies(test_fuzz_careless_apps_round2 vote3deep_detect vote3deep_demo vote3deep_train
                   vote3deep_simulate)
endif()
