#include "pcl_vote3deep/kitti/kitti_label.h"

#include <strings.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "pcl_vote3deep/io/file_io.h"

namespace pcl_vote3deep {

namespace {

// A frame's label or result file holds at most a few hundred lines: refuse anything huge up front.
constexpr std::uint64_t kMaxLabelBytes = 64 << 20;

const char* kFieldNames[16] = {"type",       "truncated",  "occluded",   "alpha",
                               "bbox_left",  "bbox_top",   "bbox_right", "bbox_bottom",
                               "height",     "width",      "length",     "location_x",
                               "location_y", "location_z", "rotation_y", "score"};

float parseFloat(const std::string& tok, int field, const std::string& file, int line) {
  const char* s = tok.c_str();
  char* end = nullptr;
  errno = 0;
  const float v = std::strtof(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE)
    throw IoError(file,
                  std::string("field ") + std::to_string(field + 1) + " (" + kFieldNames[field] +
                      ") is not a number: '" + tok + "'",
                  line);
  if (!std::isfinite(v))
    throw IoError(file,
                  std::string("field ") + std::to_string(field + 1) + " (" + kFieldNames[field] +
                      ") is not finite: '" + tok + "'",
                  line);
  return v;
}

}  // namespace

bool KittiObject::isDontCare() const { return strcasecmp(type.c_str(), "DontCare") == 0; }

KittiObject dontCareLabel(const Eigen::Vector4f& bbox) {
  KittiObject o;
  o.type = "DontCare";
  o.truncation = -1.0f;
  o.occlusion = -1;
  o.alpha = -10.0f;
  o.bbox = bbox;
  o.height = o.width = o.length = -1.0f;
  o.location = Eigen::Vector3f::Constant(-1000.0f);
  o.rotation_y = -10.0f;
  return o;
}

KittiObject parseKittiLabelLine(const std::string& text, const std::string& file, int line) {
  std::istringstream in(text);
  std::vector<std::string> tok;
  for (std::string t; in >> t;) tok.push_back(t);
  if (tok.size() != 15 && tok.size() != 16)
    throw IoError(
        file,
        "expected 15 fields (ground truth) or 16 (with score), found " + std::to_string(tok.size()),
        line);
  KittiObject o;
  o.type = tok[0];
  float v[16];
  for (std::size_t i = 1; i < tok.size(); ++i)
    v[i] = parseFloat(tok[i], static_cast<int>(i), file, line);
  o.truncation = v[1];
  if (v[2] != std::floor(v[2]))
    throw IoError(file, "field 3 (occluded) is not an integer: '" + tok[2] + "'", line);
  o.occlusion = static_cast<int>(v[2]);
  o.alpha = v[3];
  o.bbox = Eigen::Vector4f(v[4], v[5], v[6], v[7]);
  for (int i = 6; i <= 7; ++i)
    if (v[i] < v[i - 2])
      throw IoError(file,
                    std::string("field ") + std::to_string(i + 1) + " (" + kFieldNames[i] +
                        ") is less than field " + std::to_string(i - 1) + " (" +
                        kFieldNames[i - 2] + "): '" + tok[static_cast<std::size_t>(i)] + "' < '" +
                        tok[static_cast<std::size_t>(i - 2)] + "' (an inverted 2D box)",
                    line);
  o.height = v[8];
  o.width = v[9];
  o.length = v[10];
  // KITTI marks DontCare regions (which have no 3D box) with dimensions -1.
  for (int i = 8; i <= 10; ++i) {
    const bool dont_care_marker = o.isDontCare() && v[i] == -1.0f;
    if (v[i] < 0 && !dont_care_marker)
      throw IoError(file,
                    std::string("field ") + std::to_string(i + 1) + " (" + kFieldNames[i] +
                        ") is negative: '" + tok[static_cast<std::size_t>(i)] +
                        "' (box dimensions must be >= 0; only DontCare uses -1)",
                    line);
  }
  o.location = Eigen::Vector3f(v[11], v[12], v[13]);
  o.rotation_y = v[14];
  o.has_score = tok.size() == 16;
  o.score = o.has_score ? v[15] : 0.0f;
  return o;
}

std::string formatKittiLabelLine(const KittiObject& o) {
  char buf[512];
  int n = std::snprintf(buf, sizeof(buf),
                        "%s %.2f %d %.2f %.2f %.2f %.2f %.2f %.2f %.2f %.2f %.2f %.2f %.2f %.2f",
                        o.type.c_str(), o.truncation, o.occlusion, o.alpha, o.bbox[0], o.bbox[1],
                        o.bbox[2], o.bbox[3], o.height, o.width, o.length, o.location[0],
                        o.location[1], o.location[2], o.rotation_y);
  std::string s(buf, static_cast<std::size_t>(std::max(0, n)));
  if (o.has_score) {
    std::snprintf(buf, sizeof(buf), " %.6g", o.score);
    s += buf;
  }
  return s;
}

std::vector<KittiObject> readKittiLabels(const std::string& path) {
  std::vector<KittiObject> objects;
  for (const TextLine& l : readTextLines(path, kMaxLabelBytes, "label file"))
    objects.push_back(parseKittiLabelLine(l.text, path, l.number));
  return objects;
}

std::vector<KittiObject> readKittiResults(const std::string& path) {
  std::vector<KittiObject> objects;
  for (const TextLine& l : readTextLines(path, kMaxLabelBytes, "result file")) {
    objects.push_back(parseKittiLabelLine(l.text, path, l.number));
    if (!objects.back().has_score)
      throw IoError(path,
                    "a result line needs 16 fields (the 16th is the score), found 15: a label "
                    "file given as results?",
                    l.number);
  }
  return objects;
}

void writeKittiLabels(const std::string& path, const std::vector<KittiObject>& objects) {
  std::string text;
  for (const KittiObject& o : objects) text += formatKittiLabelLine(o) + '\n';
  writeWholeFile(path, text);
}

}  // namespace pcl_vote3deep
