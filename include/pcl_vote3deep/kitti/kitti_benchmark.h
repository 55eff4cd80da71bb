// KittiBenchmark: the fixed rules of the KITTI object detection benchmark -- its classes,
// difficulty levels, metrics, minimum overlaps and the 41-point recall sampling -- as named
// constants and small lookup functions shared by the evaluator, its reports and its tests.
#pragma once

#include <array>
#include <string>

namespace pcl_vote3deep {

/// The evaluated classes, in KITTI's order.
enum class KittiClass { kCar = 0, kPedestrian = 1, kCyclist = 2 };
/// Difficulty levels; each includes the easier ones.
enum class KittiDifficulty { kEasy = 0, kModerate = 1, kHard = 2 };
/// Metrics.  kImage: 2D box AP in the image ("Car (Detection)"); kAos: average orientation
/// similarity on the image matches ("Car (Orientation)"); kBev: bird's-eye-view AP ("Car (Bird's
/// Eye View)"); k3d: 3D box AP ("Car (3D Detection)").
enum class KittiMetric { kImage = 0, kBev = 1, k3d = 2, kAos = 3 };

constexpr std::array<KittiClass, 3> kKittiClasses = {KittiClass::kCar, KittiClass::kPedestrian,
                                                     KittiClass::kCyclist};
constexpr std::array<KittiDifficulty, 3> kKittiDifficulties = {
    KittiDifficulty::kEasy, KittiDifficulty::kModerate, KittiDifficulty::kHard};
constexpr std::array<KittiMetric, 4> kKittiMetrics = {KittiMetric::kImage, KittiMetric::kBev,
                                                      KittiMetric::k3d, KittiMetric::kAos};

/// Number of recall sample points of the benchmark (recall 0, 1/40, ..., 1).
constexpr int kKittiRecallSamples = 41;

/// Difficulty limits: minimum 2D box height (px), maximum occlusion level, maximum truncation.
constexpr std::array<double, 3> kKittiMinHeight = {40.0, 25.0, 25.0};
constexpr std::array<int, 3> kKittiMaxOcclusion = {0, 1, 2};
constexpr std::array<double, 3> kKittiMaxTruncation = {0.15, 0.30, 0.50};

/// Whether a ground-truth object with this 2D box height (px), occlusion level and truncation
/// counts in `difficulty`: taller than its minimum height, no more occluded or truncated than
/// its limits (each level includes the easier ones).
bool kittiWithinDifficulty(double bbox_height, int occlusion, double truncation,
                           KittiDifficulty difficulty);

/// Minimum overlap for a match: 0.7 Car, 0.5 Pedestrian/Cyclist (the benchmark's), or with
/// `loose` 0.5 / 0.25 / 0.25 (the easier variant common in 3D detection papers).  The same
/// values apply to the image, BEV and 3D overlaps; kAos uses the image ones.
double kittiMinOverlap(KittiClass cls, bool loose = false);

/// KITTI's type string: "Car", "Pedestrian", "Cyclist".
std::string kittiClassName(KittiClass cls);
/// The neutral ("neighbouring") type that counts neither as hit nor miss: "Van" for Car,
/// "Person_sitting" for Pedestrian, "" for Cyclist.
std::string kittiNeutralClassName(KittiClass cls);
/// Lower-case keys used in JSON: "car", "pedestrian", "cyclist"; "easy", "moderate", "hard";
/// "image", "bev", "3d", "aos".
std::string kittiClassKey(KittiClass cls);
std::string kittiDifficultyKey(KittiDifficulty difficulty);
std::string kittiMetricKey(KittiMetric metric);
/// Human-readable metric name as on KITTI's pages ("2D detection", "Orientation (AOS)",
/// "Bird's eye view", "3D detection").
std::string kittiMetricTitle(KittiMetric metric);

}  // namespace pcl_vote3deep
