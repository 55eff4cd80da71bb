# evaluation: the KITTI object benchmark's AP (image, bird's-eye view, 3D) and AOS, reports.
vote3deep_add_module(evaluation
  SOURCES
    area_under_roc_curve.cpp
    box_overlap.cpp
    score_separation.cpp
    kitti_evaluator.cpp
    kitti_bootstrap.cpp
    label_frames.cpp
    range_bins.cpp
    proportion_interval.cpp
    bev_recall_precision.cpp
    box_errors.cpp
    kitti_bev_frames.cpp
    detection_projection.cpp
    evaluation_report.cpp
  PUBLIC_DEPS pcl_vote3deep_kitti pcl_vote3deep_render
  PRIVATE_DEPS nlohmann_json::nlohmann_json Boost::boost OpenMP::OpenMP_CXX)
