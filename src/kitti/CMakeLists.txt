# kitti: everything that knows the KITTI data set -- label_2 lines (KittiObject), calib files
# (KittiCalibration) and the camera view they define (CameraFrustumFilter, a pcl::FilterIndices),
# label <-> sensor-frame boxes (kitti_box), the annotators' box sizes (kitti_label_convention),
# data set folders in KITTI layout or plain folders of clouds (FrameSource), the detections'
# result lines (kitti_results), the refinement the apps give a model file without one
# (default_refinement), the benchmark's difficulty rules (kitti_benchmark) and SemanticKITTI's
# per-point labels (semantic_kitti_labels).  It sits above
# detection (it adapts Detection) and below render, evaluation, simulation and training.
vote3deep_add_module(kitti
  SOURCES
    kitti_label.cpp
    kitti_calibration.cpp
    kitti_box.cpp
    kitti_label_convention.cpp
    kitti_benchmark.cpp
    frame_source.cpp
    camera_frustum_filter.cpp
    kitti_results.cpp
    default_refinement.cpp
    semantic_kitti_labels.cpp
  PUBLIC_DEPS pcl_vote3deep_detection pcl_vote3deep_io pcl_vote3deep_geometry pcl_common
              pcl_filters)
