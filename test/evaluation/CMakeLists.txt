vote3deep_add_gtest(test_evaluation
  SOURCES
    test_box_overlap.cpp
    test_kitti_evaluator.cpp
    test_kitti_bootstrap.cpp
    test_kitti_sample_evaluation.cpp
    test_evaluation_report.cpp
    test_range_bins.cpp
    test_score_separation.cpp
    test_bev_recall_precision.cpp
    test_box_errors.cpp
  LIBS pcl_vote3deep_evaluation nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
if(TARGET vote3deep_eval)
  vote3deep_add_gtest(test_vote3deep_eval
    SOURCES test_vote3deep_eval.cpp
    LIBS pcl_vote3deep_evaluation nlohmann_json::nlohmann_json)
  add_dependencies(test_vote3deep_eval vote3deep_eval)
  target_compile_definitions(test_vote3deep_eval PRIVATE
    VOTE3DEEP_EVAL_APP="$<TARGET_FILE:vote3deep_eval>")
endif()
