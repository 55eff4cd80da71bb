// Detection messages: the detector's detections as the node publishes them -- a
// vote3deep_ros/DetectionArray (class, score, box centre, size, yaw per object) and a
// visualization_msgs/MarkerArray (a box per detection coloured by class, its class and score as
// text, the previous frame's markers deleted first), both with the input cloud's header.
#pragma once

#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>
#include <vote3deep_ros/DetectionArray.h>

#include <vector>

#include "pcl_vote3deep/detection/detection.h"

namespace vote3deep_ros {

/// The marker namespaces: boxes and their score texts.
constexpr const char* kBoxMarkerNamespace = "vote3deep/boxes";
constexpr const char* kScoreMarkerNamespace = "vote3deep/scores";

/// The detections in the frame of `header` (the input cloud's: the detector works in the
/// sensor frame of its input).
DetectionArray toDetectionArray(const std_msgs::Header& header,
                                const std::vector<pcl_vote3deep::Detection>& detections);

/// Markers for RViz: first a DELETEALL (the previous frame's markers go), then per detection i a
/// CUBE (namespace kBoxMarkerNamespace, id i; BirdEyeView::labelColour of its class, half
/// transparent) and a TEXT_VIEW_FACING above it ("Car 0.93"; kScoreMarkerNamespace, id i).
visualization_msgs::MarkerArray toMarkerArray(
    const std_msgs::Header& header, const std::vector<pcl_vote3deep::Detection>& detections);

}  // namespace vote3deep_ros
