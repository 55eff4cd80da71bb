# io: KITTI velodyne/label/calib files and the camera view they define, PCD/PLY through
# pcl::io, data set folders.
vote3deep_add_module(io
  SOURCES
    point_cloud_io.cpp
    pcd_file.cpp
    ply_file.cpp
    file_io.cpp
    kitti_label.cpp
    kitti_calibration.cpp
    kitti_box.cpp
    kitti_label_convention.cpp
    frame_source.cpp
    camera_frustum_filter.cpp
    semantic_kitti_labels.cpp
  PUBLIC_DEPS pcl_vote3deep_geometry Eigen3::Eigen pcl_common pcl_io pcl_filters)
