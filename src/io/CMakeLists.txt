# io: point clouds (velodyne .bin, PCD, PLY read by the project's own readers), file helpers and
# the IoError they throw.  KITTI's labels, calibration and data set folders: kitti/.
vote3deep_add_module(io
  SOURCES
    point_cloud_io.cpp
    pcd_file.cpp
    ply_file.cpp
    file_io.cpp
  PUBLIC_DEPS pcl_vote3deep_geometry Eigen3::Eigen pcl_common pcl_io pcl_filters)
