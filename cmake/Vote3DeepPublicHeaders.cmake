# The installed API: the front-door headers a user of the installed library calls
# (VOTE3DEEP_FRONT_DOOR_HEADERS, the list docs/architecture.md gives) and every header they
# include, found here by following their #include lines (VOTE3DEEP_PUBLIC_HEADERS, what is
# installed).  Every other header under include/ is private to the build (apps, tests, the
# modules themselves): those of the private libraries (training, simulation) and the modules'
# internals.  test/install checks that exactly VOTE3DEEP_PUBLIC_HEADERS is installed and that
# each compiles on its own from the install tree.
set(VOTE3DEEP_FRONT_DOOR_HEADERS
  # detection: the detector, its result type, the detections JSON files and KITTI result lines
  pcl_vote3deep/detection/vote3deep_detector.h
  pcl_vote3deep/detection/detection.h
  pcl_vote3deep/detection/detection_json.h
  pcl_vote3deep/kitti/kitti_results.h
  pcl_vote3deep/detection/intensity_scale.h
  pcl_vote3deep/kitti/default_refinement.h
  pcl_vote3deep/detection/non_maximum_suppression.h
  # engine: model files and where the bundled ones are
  pcl_vote3deep/engine/model_file.h
  pcl_vote3deep/engine/bundled_model_directory.h
  # features: the cell-feature filter and its PCL point type
  pcl_vote3deep/features/voxel_feature_estimation.h
  pcl_vote3deep/features/point_types.h
  # io: clouds; kitti: KITTI labels, calibration, boxes, the camera view, frame folders
  pcl_vote3deep/io/point_cloud_io.h
  pcl_vote3deep/io/pcd_file.h
  pcl_vote3deep/kitti/kitti_label.h
  pcl_vote3deep/kitti/kitti_calibration.h
  pcl_vote3deep/kitti/kitti_box.h
  pcl_vote3deep/kitti/camera_frustum_filter.h
  pcl_vote3deep/kitti/frame_source.h
  pcl_vote3deep/io/io_error.h
  # evaluation: KITTI AP of label folders, reports, ranges, 3D results into the image
  pcl_vote3deep/evaluation/kitti_evaluator.h
  pcl_vote3deep/evaluation/label_frames.h
  pcl_vote3deep/evaluation/evaluation_report.h
  pcl_vote3deep/evaluation/range_bins.h
  pcl_vote3deep/evaluation/detection_projection.h
  # geometry: the box type
  pcl_vote3deep/geometry/oriented_box.h
  # render: PNG images, PR curves, bird's-eye views
  pcl_vote3deep/render/rgb_image.h
  pcl_vote3deep/render/pr_curve_plot.h
  pcl_vote3deep/render/bird_eye_view.h
  # the point types every template is instantiated for, the export macro
  pcl_vote3deep/point_type_lists.h
  pcl_vote3deep/exports.h
)

# The closure of the front door under #include "pcl_vote3deep/...".
set(VOTE3DEEP_PUBLIC_HEADERS "")
set(_todo ${VOTE3DEEP_FRONT_DOOR_HEADERS})
while(_todo)
  list(POP_FRONT _todo _header)
  if(_header IN_LIST VOTE3DEEP_PUBLIC_HEADERS)
    continue()
  endif()
  set(_file ${CMAKE_CURRENT_LIST_DIR}/../include/${_header})
  if(NOT EXISTS ${_file})
    message(FATAL_ERROR "Vote3DeepPublicHeaders: ${_header} is not under include/")
  endif()
  list(APPEND VOTE3DEEP_PUBLIC_HEADERS ${_header})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_file})
  file(STRINGS ${_file} _includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]pcl_vote3deep/")
  foreach(_line IN LISTS _includes)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" _inc "${_line}")
    list(APPEND _todo ${_inc})
  endforeach()
endwhile()
list(SORT VOTE3DEEP_PUBLIC_HEADERS)
unset(_todo)
unset(_header)
unset(_file)
unset(_includes)
unset(_inc)
