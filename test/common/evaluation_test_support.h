// Helpers for the evaluation tests: label objects built field by field.
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/kitti_evaluator.h"

namespace pcl_vote3deep {
namespace test {

/// An object with a 2D box (l, t, r, b) and a 3D box (bottom centre x, y, z; h, w, l; ry).
inline KittiObject makeObject(const std::string& type, float l, float t, float r, float b, float x,
                              float y, float z, float h = 1.5f, float w = 1.6f, float len = 4.0f,
                              float ry = 0.0f) {
  KittiObject o;
  o.type = type;
  o.bbox = Eigen::Vector4f(l, t, r, b);
  o.location = Eigen::Vector3f(x, y, z);
  o.height = h;
  o.width = w;
  o.length = len;
  o.rotation_y = ry;
  o.alpha = ry;
  return o;
}

inline KittiObject withScore(KittiObject o, float score) {
  o.score = score;
  o.has_score = true;
  return o;
}

inline KittiObject shifted(KittiObject o, float du_px, float dx_m) {
  o.bbox[0] += du_px;
  o.bbox[2] += du_px;
  o.location.x() += dx_m;
  return o;
}

/// A standard easy car (100 px high, fully visible) at image column u, lateral position x.
inline KittiObject easyCar(float u = 500.0f, float x = 0.0f) {
  return makeObject("Car", u, 150.0f, u + 120.0f, 250.0f, x, 1.6f, 20.0f);
}

/// n frames with ids "f000", "f001", ...
inline std::vector<FrameLabels> makeFrames(int n) {
  std::vector<FrameLabels> frames(n);
  for (int i = 0; i < n; ++i) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "f%03d", i);
    frames[i].id = buf;
  }
  return frames;
}

}  // namespace test
}  // namespace pcl_vote3deep
