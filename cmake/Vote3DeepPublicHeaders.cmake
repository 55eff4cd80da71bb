# The headers a user of the installed library calls, and what they include: the detector, its
# intensity-scale rule and its KITTI adaptor, the features filter, io (detections JSON included),
# evaluation (range bins included), model files, geometry and the
# simulator's front door (frame_simulator.h, dataset_runner.h, simulation_config.h), and where
# the installed models are (bundled_model_directory.h).  Only these are installed; every other
# header under include/ is private to the build (apps, tests, the modules themselves), like
# src/engine/voting_kernels.h.  test/install checks that each one
# compiles on its own from the install tree, which also proves the list closed under #include.
set(VOTE3DEEP_PUBLIC_HEADERS
  pcl_vote3deep/detection/box_fit.h
  pcl_vote3deep/detection/centre_refinement.h
  pcl_vote3deep/kitti/default_refinement.h
  pcl_vote3deep/detection/detection.h
  pcl_vote3deep/detection/heading_refinement.h
  pcl_vote3deep/detection/intensity_scale.h
  pcl_vote3deep/detection/impl/vote3deep_detector.hpp
  pcl_vote3deep/kitti/kitti_results.h
  pcl_vote3deep/detection/non_maximum_suppression.h
  pcl_vote3deep/detection/orientation_bins.h
  pcl_vote3deep/detection/score_local_maxima.h
  pcl_vote3deep/detection/vote3deep_detector.h
  pcl_vote3deep/engine/bundled_model_directory.h
  pcl_vote3deep/engine/cell_hash_map.h
  pcl_vote3deep/engine/model_description.h
  pcl_vote3deep/engine/model_file.h
  pcl_vote3deep/engine/network.h
  pcl_vote3deep/engine/paper_models.h
  pcl_vote3deep/engine/score_threshold.h
  pcl_vote3deep/engine/sparse_feature_grid.h
  pcl_vote3deep/engine/sparse_voting_convolution.h
  pcl_vote3deep/evaluation/box_overlap.h
  pcl_vote3deep/evaluation/detection_projection.h
  pcl_vote3deep/evaluation/evaluation_report.h
  pcl_vote3deep/kitti/kitti_benchmark.h
  pcl_vote3deep/evaluation/kitti_evaluator.h
  pcl_vote3deep/evaluation/label_frames.h
  pcl_vote3deep/evaluation/range_bins.h
  pcl_vote3deep/evaluation/score_separation.h
  pcl_vote3deep/exports.h
  pcl_vote3deep/features/cell_grouping.h
  pcl_vote3deep/features/impl/voxel_feature_estimation.hpp
  pcl_vote3deep/features/point_types.h
  pcl_vote3deep/features/voxel_feature_estimation.h
  pcl_vote3deep/geometry/angle.h
  pcl_vote3deep/geometry/axis_aligned_box.h
  pcl_vote3deep/geometry/box_size_prior.h
  pcl_vote3deep/geometry/oriented_box.h
  pcl_vote3deep/geometry/overlap_criterion.h
  pcl_vote3deep/geometry/rotated_rectangle.h
  pcl_vote3deep/kitti/camera_frustum_filter.h
  pcl_vote3deep/detection/detection_json.h
  pcl_vote3deep/io/file_io.h
  pcl_vote3deep/kitti/frame_source.h
  pcl_vote3deep/kitti/impl/camera_frustum_filter.hpp
  pcl_vote3deep/io/io_error.h
  pcl_vote3deep/kitti/kitti_box.h
  pcl_vote3deep/kitti/kitti_calibration.h
  pcl_vote3deep/kitti/kitti_label.h
  pcl_vote3deep/kitti/kitti_label_convention.h
  pcl_vote3deep/io/pcd_file.h
  pcl_vote3deep/io/point_cloud_io.h
  pcl_vote3deep/io/scalar_field.h
  pcl_vote3deep/point_type_lists.h
  pcl_vote3deep/simulation/dataset_runner.h
  pcl_vote3deep/simulation/frame_simulator.h
  pcl_vote3deep/simulation/hdl64e_sensor.h
  pcl_vote3deep/simulation/kitti_dataset_writer.h
  pcl_vote3deep/simulation/kitti_labeler.h
  pcl_vote3deep/simulation/lidar_simulator.h
  pcl_vote3deep/simulation/material.h
  pcl_vote3deep/simulation/ray_caster.h
  pcl_vote3deep/simulation/scene.h
  pcl_vote3deep/simulation/scene_generator.h
  pcl_vote3deep/simulation/scene_object.h
  pcl_vote3deep/simulation/sim_random.h
  pcl_vote3deep/simulation/simulation_config.h
  pcl_vote3deep/simulation/triangle_mesh.h
)
