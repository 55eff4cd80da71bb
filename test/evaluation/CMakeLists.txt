vote3deep_add_gtest(test_evaluation
  SOURCES
    box_overlap_test.cpp
    kitti_evaluator_test.cpp
    kitti_bootstrap_test.cpp
    kitti_sample_evaluation_test.cpp
    evaluation_report_test.cpp
    range_bins_test.cpp
  LIBS pcl_vote3deep_evaluation nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
if(TARGET vote3deep_eval)
  vote3deep_add_gtest(test_vote3deep_eval
    SOURCES vote3deep_eval_test.cpp
    LIBS pcl_vote3deep_evaluation nlohmann_json::nlohmann_json)
  add_dependencies(test_vote3deep_eval vote3deep_eval)
  target_compile_definitions(test_vote3deep_eval PRIVATE
    VOTE3DEEP_EVAL_APP="$<TARGET_FILE:vote3deep_eval>")
endif()
