// Names and constants of the KITTI object benchmark (see kitti_benchmark.h).
#include "pcl_vote3deep/kitti/kitti_benchmark.h"

namespace pcl_vote3deep {

bool kittiWithinDifficulty(double bbox_height, int occlusion, double truncation,
                           KittiDifficulty difficulty) {
  const int d = static_cast<int>(difficulty);
  return occlusion <= kKittiMaxOcclusion[d] && truncation <= kKittiMaxTruncation[d] &&
         bbox_height > kKittiMinHeight[d];
}

double kittiMinOverlap(KittiClass cls, bool loose) {
  if (cls == KittiClass::kCar) return loose ? 0.5 : 0.7;
  return loose ? 0.25 : 0.5;
}

std::string kittiClassName(KittiClass cls) {
  switch (cls) {
    case KittiClass::kCar:
      return "Car";
    case KittiClass::kPedestrian:
      return "Pedestrian";
    case KittiClass::kCyclist:
      return "Cyclist";
  }
  return "";
}

std::string kittiNeutralClassName(KittiClass cls) {
  switch (cls) {
    case KittiClass::kCar:
      return "Van";
    case KittiClass::kPedestrian:
      return "Person_sitting";
    case KittiClass::kCyclist:
      return "";
  }
  return "";
}

std::string kittiClassKey(KittiClass cls) {
  switch (cls) {
    case KittiClass::kCar:
      return "car";
    case KittiClass::kPedestrian:
      return "pedestrian";
    case KittiClass::kCyclist:
      return "cyclist";
  }
  return "";
}

std::string kittiDifficultyKey(KittiDifficulty difficulty) {
  switch (difficulty) {
    case KittiDifficulty::kEasy:
      return "easy";
    case KittiDifficulty::kModerate:
      return "moderate";
    case KittiDifficulty::kHard:
      return "hard";
  }
  return "";
}

std::string kittiMetricKey(KittiMetric metric) {
  switch (metric) {
    case KittiMetric::kImage:
      return "image";
    case KittiMetric::kBev:
      return "bev";
    case KittiMetric::k3d:
      return "3d";
    case KittiMetric::kAos:
      return "aos";
  }
  return "";
}

std::string kittiMetricTitle(KittiMetric metric) {
  switch (metric) {
    case KittiMetric::kImage:
      return "2D detection (image plane)";
    case KittiMetric::kBev:
      return "Bird's eye view";
    case KittiMetric::k3d:
      return "3D detection";
    case KittiMetric::kAos:
      return "Orientation (AOS)";
  }
  return "";
}

}  // namespace pcl_vote3deep
