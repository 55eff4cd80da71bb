// Detections as JSON: one frame's sensor-frame detections (class, score, box, orientation bin),
// the file `vote3deep_detect --format json` writes and `vote3deep_bev` / `vote3deep_demo` read.
// The mapping of a Detection and of its OrientedBox is described once (nlohmann's
// NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE, in detection_json.cpp) and serves both directions, so the
// keys are the structs' member names:
//
//   {"frame": "000000",
//    "axes": "sensor: x forward, y left, z up (m); yaw counter-clockwise about z from +x (rad)",
//    "detections": [{"class_name": "Car", "score": 1.52, "orientation_bin": 1,
//                    "box": {"bottom_center": [12.1, -3.4, -1.71], "length": 3.9,
//                            "width": 1.6, "height": 1.5, "yaw": 1.57}}]}
//
// bottom_center is the centre of the box's bottom face (OrientedBox); the box centre is
// bottom_center + (0, 0, height / 2).
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/detection/detection.h"
#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

/// The "axes" text every detections file carries, naming its frame of reference.
extern const char* const kDetectionJsonAxes;

/// One frame's detections in the sensor frame.
struct DetectionFrame {
  std::string frame;  ///< frame id (the cloud's file stem)
  std::vector<Detection> detections;
};

/// The JSON text of a frame (indented, one detection per line block, ends in a newline).
/// Numbers are written as the shortest decimal that reads back to the same float.
std::string detectionFrameToJson(const DetectionFrame& frame);

/// Parses a detections file's text; throws IoError naming `file` for text that is not JSON, or
/// lacks a field, or holds a field of the wrong type, or names other axes.
DetectionFrame detectionFrameFromJson(const std::string& text, const std::string& file);

/// Reads a detections file (detectionFrameFromJson); throws IoError naming it.
DetectionFrame readDetectionFrame(const std::string& path);

/// Writes a detections file atomically (complete or not at all); throws IoError naming it.
void writeDetectionFrame(const std::string& path, const DetectionFrame& frame);

}  // namespace pcl_vote3deep
