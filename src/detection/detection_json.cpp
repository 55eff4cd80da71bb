// Detections as JSON: the one description of Detection / OrientedBox, used both ways.
#include "pcl_vote3deep/detection/detection_json.h"

#include <charconv>
#include <nlohmann/json.hpp>

#include "pcl_vote3deep/io/file_io.h"

namespace Eigen {
// Eigen vectors as JSON arrays [x, y, z].
inline void to_json(nlohmann::json& j, const Vector3f& v) { j = {v.x(), v.y(), v.z()}; }
inline void from_json(const nlohmann::json& j, Vector3f& v) {
  if (!j.is_array() || j.size() != 3)
    throw nlohmann::json::type_error::create(302, "a 3-vector must be an array of 3 numbers", &j);
  v = Vector3f(j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>());
}
}  // namespace Eigen

namespace pcl_vote3deep {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OrientedBox, bottom_center, length, width, height, yaw)

// The sensor-frame part of a Detection (the camera-frame line of kitti/kitti_results.h is not in
// the file).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Detection, class_name, score, box, orientation_bin)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DetectionFrame, frame, detections)

const char* const kDetectionJsonAxes =
    "sensor: x forward, y left, z up (m); yaw counter-clockwise about z from +x (rad)";

namespace {

/// Every float-valued number replaced by the double nearest the shortest decimal that reads
/// back to the same float, so a score written as 1.52f prints "1.52", not 1.5199999809265137.
void shortestFloats(nlohmann::json& j) {
  if (j.is_number_float()) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), static_cast<float>(j.get<double>()));
    j = std::stod(std::string(buf, r.ptr));
  } else if (j.is_structured()) {
    for (auto& v : j) shortestFloats(v);
  }
}

}  // namespace

std::string detectionFrameToJson(const DetectionFrame& frame) {
  nlohmann::json j = frame;
  j["axes"] = kDetectionJsonAxes;
  shortestFloats(j);
  return j.dump(1) + "\n";
}

DetectionFrame detectionFrameFromJson(const std::string& text, const std::string& file) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object()) throw IoError(file, "a detections file must hold one JSON object");
    if (j.contains("axes") && j["axes"] != kDetectionJsonAxes)
      throw IoError(file, "unknown axes '" + j["axes"].dump() + "' (expected the sensor frame)");
    return j.get<DetectionFrame>();
  } catch (const nlohmann::json::exception& e) {
    throw IoError(file, std::string("not a detections file: ") + e.what());
  }
}

DetectionFrame readDetectionFrame(const std::string& path) {
  constexpr std::uint64_t kMaxBytes = 256u << 20;
  return detectionFrameFromJson(readWholeFile(path, kMaxBytes), path);
}

void writeDetectionFrame(const std::string& path, const DetectionFrame& frame) {
  writeWholeFileAtomic(path, detectionFrameToJson(frame));
}

}  // namespace pcl_vote3deep
