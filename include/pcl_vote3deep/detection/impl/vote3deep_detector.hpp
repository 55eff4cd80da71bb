// Vote3DeepDetector implementation (see vote3deep_detector.h).
#pragma once

#include <omp.h>
#include <pcl/filters/crop_box.h>
#include <pcl/type_traits.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/detection/score_local_maxima.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/shared_first_layer.h"
#include "pcl_vote3deep/exports.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"

namespace pcl_vote3deep {

namespace detail {
inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
/// Candidates per class and orientation kept before NMS (highest scores): bounds NMS's cost
/// when a threshold is set too low.
constexpr std::size_t kMaxCandidatesPerPass = 1024;
}  // namespace detail

template <typename PointT>
Vote3DeepDetector<PointT>::Vote3DeepDetector() = default;

template <typename PointT>
void Vote3DeepDetector<PointT>::addModel(const Model& model) {
  if (!model.network)
    throw std::invalid_argument("Vote3DeepDetector::addModel: model without a network");
  const ModelMetadata& m = model.metadata;
  if (m.class_name.empty())
    throw std::invalid_argument("Vote3DeepDetector::addModel: model without a class name");
  if (!(m.cell_size > 0) || !std::isfinite(m.cell_size))
    throw std::invalid_argument("Vote3DeepDetector::addModel: " + m.class_name +
                                " model has an invalid cell size");
  if (!(m.box.length > 0 && m.box.width > 0 && m.box.height > 0))
    throw std::invalid_argument("Vote3DeepDetector::addModel: " + m.class_name +
                                " model has no fixed box (length, width, height must be > 0)");
  if (model.network->inputChannels() != kNumVoxelFeatures)
    throw std::invalid_argument("Vote3DeepDetector::addModel: " + m.class_name + " model takes " +
                                std::to_string(model.network->inputChannels()) +
                                " input channels, the features have " +
                                std::to_string(kNumVoxelFeatures));
  if (!models_.empty() && models_.front().metadata.intensity_scale != m.intensity_scale)
    throw std::invalid_argument("Vote3DeepDetector::addModel: the " + m.class_name +
                                " model was trained on another intensity scale than the " +
                                models_.front().metadata.class_name + " model");
  const double span = OrientationBins(1, m.orientation_span).span();  // validates
  for (const Model& o : models_) {
    if (o.metadata.class_name == m.class_name)
      throw std::invalid_argument("Vote3DeepDetector::addModel: a " + m.class_name +
                                  " model is already set");
    if (std::abs(OrientationBins(1, o.metadata.orientation_span).span() - span) > 1e-3)
      throw std::invalid_argument("Vote3DeepDetector::addModel: the " + m.class_name +
                                  " model's orientation span differs from the " +
                                  o.metadata.class_name + " model's (all share the bins)");
  }
  models_.push_back(model);
  configureFromModels();
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setModels(const std::vector<Model>& models) {
  std::vector<Model> old;
  old.swap(models_);
  try {
    for (const Model& m : models) addModel(m);
  } catch (...) {
    models_.swap(old);
    configureFromModels();
    throw;
  }
}

template <typename PointT>
void Vote3DeepDetector<PointT>::configureFromModels() {
  thresholds_.clear();
  nms_overlaps_.clear();
  num_orientations_ = 0;
  span_ = kPi;
  heading_.classes.clear();
  principal_axis_.classes.clear();
  centre_.classes.clear();
  box_fit_.classes.clear();
  box_fit_priors_.clear();
  score_searches_.clear();
  for (const Model& m : models_) {
    const ModelMetadata& md = m.metadata;
    thresholds_[md.class_name] = md.score_threshold;
    if (md.score_search) score_searches_[md.class_name] = *md.score_search;
    nms_overlaps_[md.class_name] = md.nms_overlap;
    // Exactly pi or 2 pi: the file stores the span as a float.
    span_ = std::abs(md.orientation_span - kPi) < 1e-3 ? kPi : kTwoPi;
    const ModelRefinement r = md.refinement.value_or(ModelRefinement());
    // The box fit replaces the heading refinement it starts with; with the box fit switched off
    // (setBoxFit) the class keeps the heading refinement.
    if (r.method == BoxRefinement::kBoxFit) box_fit_.classes.push_back(md.class_name);
    if (r.method == BoxRefinement::kCentre) centre_.classes.push_back(md.class_name);
    switch (r.headingMethod()) {
      case HeadingMethod::kBin:
        break;
      case HeadingMethod::kCloseness:
        heading_.classes.push_back(md.class_name);
        break;
      case HeadingMethod::kPrincipalAxis:
        principal_axis_.classes.push_back(md.class_name);
        break;
    }
    // The prior an explicit setBoxFit uses: the model's (others: setBoxFitPrior).
    if (r.method == BoxRefinement::kBoxFit) box_fit_priors_[md.class_name] = r.size_prior;
  }
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setNumOrientations(int n) {
  if (n < 0 || n > 360)
    throw std::invalid_argument("Vote3DeepDetector::setNumOrientations: " + std::to_string(n) +
                                " outside [0, 360]");
  num_orientations_ = n;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setOrientationSpan(double span) {
  OrientationBins check(1, span);  // validates
  span_ = check.span();
}

template <typename PointT>
OrientationBins Vote3DeepDetector<PointT>::orientationBins() const {
  int n = num_orientations_;
  if (n == 0)
    for (const Model& m : models_) n = std::max(n, m.metadata.orientation_bins);
  return OrientationBins(std::max(1, n), span_);
}

template <typename PointT>
bool Vote3DeepDetector<PointT>::runsOnBin(std::size_t mi, int k) const {
  const OrientationBins bins = orientationBins();
  if (mi >= models_.size() || k < 0 || k >= bins.count()) return false;
  const int own = models_[mi].metadata.orientation_bins;
  // An explicit N, or a model count that does not divide N: every bin.
  if (num_orientations_ != 0 || own < 1 || bins.count() % own != 0) return true;
  return bins.isCoarseBin(k, own);
}

template <typename PointT>
void Vote3DeepDetector<PointT>::requireModelOf(const char* setter,
                                               const std::string& class_name) const {
  std::string classes;
  for (const Model& m : models_) {
    if (m.metadata.class_name == class_name) return;
    classes += (classes.empty() ? "" : ", ") + m.metadata.class_name;
  }
  throw std::invalid_argument(
      std::string("Vote3DeepDetector::") + setter + ": no model of class '" + class_name + "' (" +
      (classes.empty() ? "no model set: set the models first" : "the models' classes: " + classes) +
      "; names are case-sensitive)");
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setScoreThreshold(const std::string& class_name, float threshold) {
  if (!std::isfinite(threshold))
    throw std::invalid_argument("Vote3DeepDetector::setScoreThreshold: non-finite threshold");
  requireModelOf("setScoreThreshold", class_name);
  thresholds_[class_name] = threshold;
}

template <typename PointT>
float Vote3DeepDetector<PointT>::getScoreThreshold(const std::string& class_name) const {
  const auto it = thresholds_.find(class_name);
  return it != thresholds_.end() ? it->second : 0.0f;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setNmsOverlap(double overlap) {
  if (!(overlap >= 0.0 && overlap <= 1.0))
    throw std::invalid_argument("Vote3DeepDetector::setNmsOverlap: overlap outside [0, 1]");
  nms_overlaps_.clear();
  for (const Model& m : models_) nms_overlaps_[m.metadata.class_name] = overlap;
}

template <typename PointT>
double Vote3DeepDetector<PointT>::getNmsOverlap(const std::string& class_name) const {
  const auto it = nms_overlaps_.find(class_name);
  return it != nms_overlaps_.end() ? it->second : kDefaultNmsOverlap;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setMaxDetectionsPerClass(int n) {
  if (n < 0) throw std::invalid_argument("Vote3DeepDetector::setMaxDetectionsPerClass: n < 0");
  max_per_class_ = n;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setCropBox(const Eigen::Vector3f& min_pt,
                                           const Eigen::Vector3f& max_pt) {
  const AxisAlignedBox box{min_pt, max_pt};
  if (box.flatAxis() >= 0)
    throw std::invalid_argument(
        "Vote3DeepDetector::setCropBox: min >= max (the crop volume must be positive)");
  crop_ = box;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setScoreSearch(const std::string& class_name,
                                               const ScoreSearch& search) {
  const std::string problem = scoreSearchProblem(search);
  if (!problem.empty())
    throw std::invalid_argument("Vote3DeepDetector::setScoreSearch: " + problem);
  score_searches_[class_name] = search;
}

template <typename PointT>
ScoreSearch Vote3DeepDetector<PointT>::getScoreSearch(const std::string& class_name) const {
  const auto it = score_searches_.find(class_name);
  return it == score_searches_.end() ? ScoreSearch() : it->second;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::getCropBox(Eigen::Vector3f& min_pt, Eigen::Vector3f& max_pt) const {
  min_pt = crop_.min_pt;
  max_pt = crop_.max_pt;
}

template <typename PointT>
bool Vote3DeepDetector<PointT>::Refinement::applies(const std::string& class_name) const {
  return std::find(classes.begin(), classes.end(), class_name) != classes.end();
}

template <typename PointT>
typename Vote3DeepDetector<PointT>::Refinement Vote3DeepDetector<PointT>::makeRefinement(
    const char* setter, const std::vector<std::string>& classes, float margin,
    float clearance) const {
  if (!(margin >= 0.0f && margin <= 10.0f) || !(clearance >= 0.0f && clearance <= 10.0f))
    throw std::invalid_argument(std::string("Vote3DeepDetector::") + setter +
                                ": margin and clearance must be in [0, 10] m");
  for (const std::string& c : classes) requireModelOf(setter, c);
  return Refinement{classes, margin, clearance};
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setHeadingRefinement(const std::vector<std::string>& classes,
                                                     float margin, float clearance) {
  heading_ = makeRefinement("setHeadingRefinement", classes, margin, clearance);
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setPrincipalAxisHeading(const std::vector<std::string>& classes,
                                                        float margin, float clearance, float top) {
  if (!(top >= clearance && top <= 10.0f))
    throw std::invalid_argument(
        "Vote3DeepDetector::setPrincipalAxisHeading: top must be in [clearance, 10] m");
  principal_axis_ = makeRefinement("setPrincipalAxisHeading", classes, margin, clearance);
  principal_axis_top_ = top;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setBoxFit(const std::vector<std::string>& classes, float margin,
                                          float clearance) {
  box_fit_ = makeRefinement("setBoxFit", classes, margin, clearance);
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setBoxFitPrior(const std::string& class_name,
                                               const BoxSizePrior& prior) {
  if (const char* dim = prior.invalidDimension())
    throw std::invalid_argument("Vote3DeepDetector::setBoxFitPrior: " + class_name + "'s " + dim +
                                ": mean and sd must be finite and > 0");
  box_fit_priors_[class_name] = prior;
}

template <typename PointT>
const BoxSizePrior* Vote3DeepDetector<PointT>::getBoxFitPrior(const std::string& class_name) const {
  const auto it = box_fit_priors_.find(class_name);
  return it == box_fit_priors_.end() ? nullptr : &it->second;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setCentreRefinement(const std::vector<std::string>& classes,
                                                    float margin, float clearance) {
  centre_ = makeRefinement("setCentreRefinement", classes, margin, clearance);
}

template <typename PointT>
void Vote3DeepDetector<PointT>::footprintPoints(const OrientedBox& b, float margin, float clearance,
                                                const pcl::Indices& kept,
                                                std::vector<Eigen::Vector2f>& out) const {
  std::vector<Eigen::Vector3f> points;
  footprintPoints(b, margin, clearance, 0.0f, kept, points);
  out.clear();
  out.reserve(points.size());
  for (const Eigen::Vector3f& p : points) out.emplace_back(p.x(), p.y());
}

template <typename PointT>
void Vote3DeepDetector<PointT>::footprintPoints(const OrientedBox& b, float margin, float clearance,
                                                float top_margin, const pcl::Indices& kept,
                                                std::vector<Eigen::Vector3f>& out) const {
  const PointCloud& cloud = *run_cloud_;
  const float c = std::cos(b.yaw), s = std::sin(b.yaw);
  const float hx = 0.5f * b.length + margin, hy = 0.5f * b.width + margin;
  const float z0 = b.bottom_center.z() + clearance,
              z1 = b.bottom_center.z() + b.height + top_margin;
  out.clear();
  for (const auto i : kept) {
    const PointT& p = cloud[i];
    if (p.z < z0 || p.z > z1) continue;
    const float dx = p.x - b.bottom_center.x(), dy = p.y - b.bottom_center.y();
    const float u = c * dx + s * dy, v = -s * dx + c * dy;
    if (std::abs(u) <= hx && std::abs(v) <= hy) out.emplace_back(p.x, p.y, p.z);
  }
}

template <typename PointT>
void Vote3DeepDetector<PointT>::ringHeights(const OrientedBox& b, const GroundRing& ring,
                                            const pcl::Indices& kept,
                                            std::vector<float>& out) const {
  const PointCloud& cloud = *run_cloud_;
  const float c = std::cos(b.yaw), s = std::sin(b.yaw);
  out.clear();
  for (const auto i : kept) {
    const PointT& p = cloud[i];
    if (!(std::abs(p.z - b.bottom_center.z()) <= ring.band)) continue;
    const float dx = p.x - b.bottom_center.x(), dy = p.y - b.bottom_center.y();
    const float beyond = std::max(std::abs(c * dx + s * dy) - 0.5f * b.length,
                                  std::abs(-s * dx + c * dy) - 0.5f * b.width);
    if (beyond >= ring.inner && beyond <= ring.outer) out.push_back(p.z);
  }
}

template <typename PointT>
void Vote3DeepDetector<PointT>::refineBoxes(std::vector<Detection>& detections,
                                            const pcl::Indices& kept,
                                            const OrientationBins& bins) const {
  HeadingSearch search;
  search.half_width = 0.5 * bins.width();
  const Eigen::Vector2f sensor = run_cloud_->sensor_origin_.template head<2>();
  const GroundRing ring;
  BoxFitOptions fit;
  fit.heading = search;
  // The heading on the points low on the car (its roof and windows fill the footprint and blur
  // the L), and the length on whichever axis of the L fits better (docs/detection.md, "Box fit").
  fit.heading_band = kBoxFitHeadingBand;
  fit.quarter_turn = true;
  // Each detection's refinement reads the cloud and writes its own box only: the detections
  // go on the threads (the same boxes for any thread count).
  const int threads = num_threads_ > 0 ? num_threads_ : omp_get_max_threads();
  const int n = static_cast<int>(detections.size());
  std::exception_ptr failure;
#pragma omp parallel num_threads(threads) if (threads > 1 && n > 1)
  {
    std::vector<Eigen::Vector2f> pts;
    std::vector<Eigen::Vector3f> pts3;
    std::vector<float> heights;
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < n; ++i) {
      try {
        Detection& d = detections[static_cast<std::size_t>(i)];
        OrientedBox& b = d.box;
        const auto prior = box_fit_priors_.find(d.class_name);
        if (box_fit_.applies(d.class_name) && sensor.allFinite() &&
            prior != box_fit_priors_.end()) {
          // The ground first: the window's clearance is above it, so the road stays out.
          ringHeights(b, ring, kept, heights);
          const std::optional<float> ground = groundHeight(heights, ring.min_points);
          if (ground) b.bottom_center.z() = *ground;
          footprintPoints(b, box_fit_.margin, box_fit_.clearance, box_fit_.margin, kept, pts3);
          b = fitBox(pts3, b, sensor, ground, prior->second, fit);
        } else if (principal_axis_.applies(d.class_name)) {
          // The window stands on the local ground (the box keeps its bottom: that is the centre
          // refinement's) and is the square of the box's longer side and the disc it reaches,
          // whatever the heading: a crossing object's points lie across the bin's box.
          OrientedBox window = b;
          ringHeights(b, ring, kept, heights);
          if (const auto ground = groundHeight(heights, ring.min_points))
            window.bottom_center.z() = *ground;
          window.length = window.width = std::max(b.length, b.width);
          window.height = principal_axis_top_;
          footprintPoints(window, principal_axis_.margin, principal_axis_.clearance, kept, pts);
          // Relative to the box centre (the floats' precision), as for the closeness search.
          const float reach = 0.5f * window.length + principal_axis_.margin;
          std::size_t n_in = 0;
          for (const Eigen::Vector2f& p : pts) {
            const Eigen::Vector2f q = p - b.bottom_center.head<2>();
            if (q.squaredNorm() <= reach * reach) pts[n_in++] = q;
          }
          pts.resize(n_in);
          b.yaw = static_cast<float>(principalAxisHeading(pts, b.yaw, PrincipalAxisSearch()));
        } else if (heading_.applies(d.class_name)) {
          footprintPoints(b, heading_.margin, heading_.clearance, kept, pts);
          // Relative to the box centre (the closeness criterion is translation-invariant, the
          // floats' precision is not).  Not wrapped: the heading stays within half a bin of the
          // bin's, on the bin's side of a half turn (wrapping a refined 0 - epsilon to
          // pi - epsilon would flip the reported direction).
          for (Eigen::Vector2f& p : pts) p -= b.bottom_center.head<2>();
          b.yaw = static_cast<float>(refineHeading(pts, b.yaw, search));
        }
        if (centre_.applies(d.class_name) && sensor.allFinite()) {
          ringHeights(b, ring, kept, heights);
          if (const auto ground = groundHeight(heights, ring.min_points))
            b.bottom_center.z() = *ground;
          footprintPoints(b, centre_.margin, centre_.clearance, kept, pts);
          b.bottom_center.head<2>() = refineCentreAcrossRay(pts, b.bottom_center.head<2>(), sensor);
        }
      } catch (...) {
#pragma omp critical(vote3deep_detector_refine_failure)
        if (!failure) failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setNumThreads(int n) {
  if (n < 0) throw std::invalid_argument("Vote3DeepDetector::setNumThreads: n < 0");
  num_threads_ = n;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setIntensityScale(float full_scale) {
  if (!(full_scale >= 0.0f) || !std::isfinite(full_scale))
    throw std::invalid_argument(
        "Vote3DeepDetector::setIntensityScale: " + std::to_string(full_scale) +
        " is not a full scale (> 0, or kAutoIntensityScale)");
  intensity_scale_ = full_scale;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::setIntensityFieldScale(float type_scale) {
  if (!(type_scale >= 0.0f) || !std::isfinite(type_scale))
    throw std::invalid_argument(
        "Vote3DeepDetector::setIntensityFieldScale: " + std::to_string(type_scale) +
        " is not a full scale (> 0, or 0 for none)");
  intensity_field_scale_ = type_scale;
}

template <typename PointT>
typename Vote3DeepDetector<PointT>::PointCloudConstPtr Vote3DeepDetector<PointT>::cloudOnModelScale(
    const pcl::Indices& kept) {
  if constexpr (pcl::traits::has_intensity_v<PointT>) {
    std::vector<float> values;
    values.reserve(kept.size());
    for (const auto i : kept) values.push_back((*run_cloud_)[i].intensity);
    last_intensity_ = chooseIntensityScale(values, intensity_scale_, intensity_field_scale_);
    const float scale = last_intensity_.scale, model = models_.front().metadata.intensity_scale;
    if (scale == model) return run_cloud_;
    auto copy = std::make_shared<PointCloud>(*run_cloud_);
    // Divided rather than multiplied by model / scale: a [0, 1] cloud (kitti/'s) multiplied by 255
    // comes back to its own values (as correctly rounded float operations mostly do), so its
    // detections match the original's.
    for (const auto i : kept) (*copy)[i].intensity = (*copy)[i].intensity / scale * model;
    return copy;
  } else {
    (void)kept;
    return run_cloud_;  // no intensity: the features see 0 (VoxelFeatureEstimation)
  }
}

template <typename PointT>
pcl::Indices Vote3DeepDetector<PointT>::croppedIndices() const {
  pcl::Indices out;
  out.reserve(indices_->size());
  const PointCloud& cloud = *run_cloud_;
  for (const auto i : *indices_) {
    const PointT& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (crop_.excludes(p.x, p.y, p.z)) continue;
    out.push_back(i);
  }
  return out;
}

template <typename PointT>
void Vote3DeepDetector<PointT>::detect(std::vector<Detection>& detections) {
  if (busy_.busy.exchange(true))
    throw std::runtime_error(
        "Vote3DeepDetector::detect: another detect() of this detector is running (one detector "
        "per thread: give each thread its own copy)");
  struct Idle {
    std::atomic<bool>& busy;
    ~Idle() { busy.store(false); }
  } idle{busy_.busy};
  const auto t_start = std::chrono::steady_clock::now();
  detections.clear();
  timing_ = DetectionTiming();
  last_intensity_ = IntensityScaleChoice();
  if (models_.empty())
    throw std::runtime_error("Vote3DeepDetector::detect: no model set (addModel)");
  if (!input_) throw std::runtime_error("Vote3DeepDetector::detect: no input cloud set");
  if (!initCompute()) throw std::runtime_error("Vote3DeepDetector::detect: invalid indices");
  run_cloud_ = input_;
  struct Release {
    PointCloudConstPtr& cloud;
    ~Release() { cloud.reset(); }
  } release{run_cloud_};
  try {
    checkIndicesInCloud("pcl_vote3deep::Vote3DeepDetector::detect", *indices_, run_cloud_->size());
  } catch (...) {
    deinitCompute();
    throw;
  }

  auto t0 = std::chrono::steady_clock::now();
  const auto kept = std::make_shared<pcl::Indices>(croppedIndices());
  timing_.crop_ms = detail::msSince(t0);
  timing_.input_points = kept->size();
  for (const Model& m : models_) {
    timing_.class_ms[m.metadata.class_name] = 0.0;
    timing_.layer_stats[m.metadata.class_name].assign(m.network->numLayers(), LayerStats());
  }
  if (kept->empty()) {
    deinitCompute();
    timing_.total_ms = detail::msSince(t_start);
    return;
  }

  PointCloudConstPtr features_input;
  try {
    features_input = cloudOnModelScale(*kept);
  } catch (...) {
    deinitCompute();
    throw;
  }

  const OrientationBins bins = orientationBins();
  const int n_bins = bins.count();
  // Cell sizes: one feature grid per (bin, cell size), shared by the models of that size.
  std::vector<float> cell_sizes;
  for (const Model& m : models_)
    if (std::find(cell_sizes.begin(), cell_sizes.end(), m.metadata.cell_size) == cell_sizes.end())
      cell_sizes.push_back(m.metadata.cell_size);

  struct PassResult {
    std::vector<std::vector<Detection>> candidates;  // per model
    double features_ms = 0;
    std::vector<double> class_ms;
    std::vector<std::vector<LayerStats>> stats;  // per model
    std::vector<char> ran;                       // per model: its network ran in this pass
    std::size_t cells = 0;
    SparseFeatureGrid grid;  // the pass's features, freed once its networks ran
    // The first layers its models share (SharedFirstLayer), one group per compatible set of
    // two or more; shared_of: per model, its group or -1.
    struct Shared {
      std::unique_ptr<SharedFirstLayer> layer;
      std::vector<std::size_t> models;  // the layer's network order
      SparseFeatureGrid out;            // freed with the grid
      LayerStats stats;
    };
    std::vector<Shared> shared;
    std::vector<int> shared_of;
    double shared_ms = 0;
  };
  std::vector<PassResult> passes(static_cast<std::size_t>(n_bins) * cell_sizes.size());
  const int threads = num_threads_ > 0 ? num_threads_ : omp_get_max_threads();
  const int n_passes = static_cast<int>(passes.size());
  // The networks to run: (pass, model).  Passes go in groups of one per thread: their features
  // side by side, then their networks, the most multiply-adds per cell first, so that the long
  // ones start first and the short ones fill in (a model on fewer bins than the others, e.g. the
  // cyclist at 1 of 2, does not set the wall time of the pass it runs in); a group's grids are
  // freed before the next (memory as one pass per thread).
  std::vector<std::vector<std::size_t>> pass_models(passes.size());
  std::size_t n_tasks_total = 0;
  for (int p = 0; p < n_passes; ++p) {
    PassResult& r = passes[static_cast<std::size_t>(p)];
    r.candidates.resize(models_.size());
    r.class_ms.assign(models_.size(), 0.0);
    r.stats.resize(models_.size());
    r.ran.assign(models_.size(), 0);
    for (std::size_t mi = 0; mi < models_.size(); ++mi)
      if (models_[mi].metadata.cell_size == cell_sizes[static_cast<std::size_t>(p / n_bins)] &&
          runsOnBin(mi, p % n_bins))
        pass_models[static_cast<std::size_t>(p)].push_back(mi);
    n_tasks_total += pass_models[static_cast<std::size_t>(p)].size();
    r.shared_of.assign(models_.size(), -1);
    if (!share_first_layer_) continue;
    std::vector<std::vector<std::size_t>> groups;
    for (const std::size_t mi : pass_models[static_cast<std::size_t>(p)]) {
      auto g = std::find_if(groups.begin(), groups.end(), [&](const std::vector<std::size_t>& x) {
        return SharedFirstLayer::compatible(*models_[x.front()].network, *models_[mi].network);
      });
      if (g == groups.end())
        groups.push_back({mi});
      else
        g->push_back(mi);
    }
    for (const std::vector<std::size_t>& g : groups) {
      if (g.size() < 2) continue;
      typename PassResult::Shared sh;
      std::vector<const Network*> nets;
      for (const std::size_t mi : g) {
        nets.push_back(models_[mi].network.get());
        r.shared_of[mi] = static_cast<int>(r.shared.size());
      }
      sh.layer = std::make_unique<SharedFirstLayer>(nets);
      sh.models = g;
      r.shared.push_back(std::move(sh));
    }
  }
  std::vector<double> work(models_.size(), 0.0);
  for (std::size_t mi = 0; mi < models_.size(); ++mi) {
    const Network& net = *models_[mi].network;
    for (std::size_t l = 0; l < net.numLayers(); ++l)
      work[mi] += static_cast<double>(net.layer(l).kernel().volume()) * net.layer(l).inChannels() *
                  net.layer(l).outChannels();
  }
  // Passes and networks on the threads (each single-threaded); a single network uses the
  // engine's inner parallelism instead.
  const bool outer = threads > 1 && (n_passes > 1 || n_tasks_total > 1) &&
                     parallelism_ == Parallelism::kOrientations;
  const int saved_threads = omp_get_max_threads();
  if (!outer) omp_set_num_threads(threads);
  const int group = outer ? threads : 1;

  std::exception_ptr failure;
  for (int p0 = 0; p0 < n_passes; p0 += group) {
    const int p1 = std::min(n_passes, p0 + group);
    std::vector<std::pair<int, std::size_t>> tasks;
    for (int p = p0; p < p1; ++p)
      for (const std::size_t mi : pass_models[static_cast<std::size_t>(p)])
        tasks.emplace_back(p, mi);
    std::stable_sort(tasks.begin(), tasks.end(),
                     [&](const auto& a, const auto& b) { return work[a.second] > work[b.second]; });
    const int n_tasks = static_cast<int>(tasks.size());
    std::vector<std::pair<int, std::size_t>> shared_tasks;  // (pass, group)
    for (int p = p0; p < p1; ++p)
      for (std::size_t g = 0; g < passes[static_cast<std::size_t>(p)].shared.size(); ++g)
        shared_tasks.emplace_back(p, g);
    const int n_shared = static_cast<int>(shared_tasks.size());
#pragma omp parallel num_threads(threads) if (outer)
    {
#pragma omp for schedule(dynamic, 1)
      for (int p = p0; p < p1; ++p) {
        try {
          PassResult& r = passes[static_cast<std::size_t>(p)];
          auto tf = std::chrono::steady_clock::now();
          VoxelFeatureEstimation<PointT> vfe;
          vfe.setInputCloud(features_input);
          vfe.setIndices(kept);
          vfe.setCellSize(cell_sizes[static_cast<std::size_t>(p / n_bins)]);
          vfe.setYaw(static_cast<float>(bins.gridYaw(p % n_bins)));
          vfe.computeFeatureGrid(r.grid);
          r.features_ms = detail::msSince(tf);
          r.cells = r.grid.size();
        } catch (...) {
#pragma omp critical(vote3deep_detector_failure)
          if (!failure) failure = std::current_exception();
        }
      }
#pragma omp for schedule(dynamic, 1)
      for (int t = 0; t < n_shared; ++t) {
        try {
          PassResult& r =
              passes[static_cast<std::size_t>(shared_tasks[static_cast<std::size_t>(t)].first)];
          typename PassResult::Shared& sh =
              r.shared[shared_tasks[static_cast<std::size_t>(t)].second];
          if (!r.grid.empty()) sh.layer->forward(r.grid, sh.out, &sh.stats);
        } catch (...) {
#pragma omp critical(vote3deep_detector_failure)
          if (!failure) failure = std::current_exception();
        }
      }
#pragma omp for schedule(dynamic, 1)
      for (int t = 0; t < n_tasks; ++t) {
        try {
          const int p = tasks[static_cast<std::size_t>(t)].first;
          const std::size_t mi = tasks[static_cast<std::size_t>(t)].second;
          const int k = p % n_bins;
          PassResult& r = passes[static_cast<std::size_t>(p)];
          const SparseFeatureGrid& grid = r.grid;
          const Model& m = models_[mi];
          r.ran[mi] = 1;
          auto tc = std::chrono::steady_clock::now();
          std::vector<ScoredCell> cells;
          const int sg = r.shared_of[mi];
          double shared_ms = 0.0;  // this model's part of a shared first layer
          if (!grid.empty() && sg >= 0) {
            const typename PassResult::Shared& sh = r.shared[static_cast<std::size_t>(sg)];
            const std::size_t pos = static_cast<std::size_t>(
                std::find(sh.models.begin(), sh.models.end(), mi) - sh.models.begin());
            cells = m.network->forwardScoresAfterFirst(
                sh.out, sh.layer->maps(pos), getScoreThreshold(m.metadata.class_name), &r.stats[mi],
                getScoreSearch(m.metadata.class_name));
            r.stats[mi][0] = sh.layer->layerStats(pos, sh.stats, r.stats[mi][1]);
            shared_ms = r.stats[mi][0].seconds * 1e3;
          } else if (!grid.empty()) {
            cells = m.network->forwardScores(grid, getScoreThreshold(m.metadata.class_name),
                                             &r.stats[mi], getScoreSearch(m.metadata.class_name));
          }
          cells = scoreLocalMaxima(cells);
          if (cells.size() > detail::kMaxCandidatesPerPass) {
            std::nth_element(
                cells.begin(), cells.begin() + detail::kMaxCandidatesPerPass, cells.end(),
                [](const ScoredCell& a, const ScoredCell& b) { return a.score > b.score; });
            cells.resize(detail::kMaxCandidatesPerPass);
          }
          const ObjectBox& fb = m.metadata.detectionBox();
          const float heading = static_cast<float>(bins.heading(k));
          for (const ScoredCell& c : cells) {
            Detection d;
            d.class_name = m.metadata.class_name;
            d.score = c.score;
            d.orientation_bin = k;
            d.box = OrientedBox::fromCenter(grid.cellCenter(c.cell), fb.length, fb.width, fb.height,
                                            heading);
            r.candidates[mi].push_back(std::move(d));
          }
          r.class_ms[mi] = detail::msSince(tc) + shared_ms;
        } catch (...) {
#pragma omp critical(vote3deep_detector_failure)
          if (!failure) failure = std::current_exception();
        }
      }
    }
    for (int p = p0; p < p1; ++p) {
      PassResult& r = passes[static_cast<std::size_t>(p)];
      r.grid = SparseFeatureGrid();
      for (typename PassResult::Shared& sh : r.shared) {
        r.shared_ms += sh.stats.seconds * 1e3;
        sh.out = SparseFeatureGrid();
      }
    }
  }
  if (!outer) omp_set_num_threads(saved_threads);
  if (failure) {
    deinitCompute();
    std::rethrow_exception(failure);
  }

  t0 = std::chrono::steady_clock::now();
  std::vector<Detection> candidates;
  std::vector<int> model_passes(models_.size(), 0);  // passes each model ran in
  for (const PassResult& r : passes)
    for (std::size_t mi = 0; mi < r.ran.size(); ++mi) model_passes[mi] += r.ran[mi];
  for (const PassResult& r : passes) {
    timing_.features_ms += r.features_ms;
    timing_.shared_first_layer_ms += r.shared_ms;
    timing_.occupied_cells += r.cells;
    for (std::size_t mi = 0; mi < models_.size(); ++mi) {
      if (mi >= r.class_ms.size()) continue;
      const std::string& cls = models_[mi].metadata.class_name;
      timing_.class_ms[cls] += r.class_ms[mi];
      std::vector<LayerStats>& acc = timing_.layer_stats[cls];
      const std::vector<LayerStats>& s = r.stats[mi];
      for (std::size_t l = 0; l < s.size() && l < acc.size(); ++l) {
        acc[l].cells_in += s[l].cells_in;
        acc[l].cells_out += s[l].cells_out;
        acc[l].cells_voted += s[l].cells_voted;
        acc[l].cells_scored += s[l].cells_scored;
        acc[l].multiply_adds += s[l].multiply_adds;
        acc[l].multiply_adds_nonzero += s[l].multiply_adds_nonzero;
        acc[l].fraction_nonzero += s[l].fraction_nonzero / std::max(1, model_passes[mi]);
        acc[l].seconds += s[l].seconds;
      }
    }
    for (const std::vector<Detection>& c : r.candidates)  // pass, then model order
      candidates.insert(candidates.end(), c.begin(), c.end());
  }
  timing_.candidates = candidates.size();
  detections = nonMaximumSuppression(std::move(candidates), nms_overlaps_, kDefaultNmsOverlap,
                                     nms_measure_, max_per_class_);
  if (!heading_.classes.empty() || !principal_axis_.classes.empty() || !centre_.classes.empty() ||
      !box_fit_.classes.empty())
    refineBoxes(detections, *kept, bins);
  timing_.nms_ms = detail::msSince(t0);
  deinitCompute();
  timing_.total_ms = detail::msSince(t_start);
}

template <typename PointT>
pcl::Indices pointsInDetection(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                               const Detection& detection) {
  if (!cloud) return {};
  const OrientedBox& b = detection.box;
  pcl::CropBox<PointT> crop;
  crop.setInputCloud(cloud);
  crop.setMin(Eigen::Vector4f(-0.5f * b.length, -0.5f * b.width, 0.0f, 1.0f));
  crop.setMax(Eigen::Vector4f(0.5f * b.length, 0.5f * b.width, b.height, 1.0f));
  // CropBox transforms the box by (translation, rotation): the box frame in the sensor frame.
  crop.setTranslation(b.bottom_center);
  crop.setRotation(Eigen::Vector3f(0.0f, 0.0f, b.yaw));
  pcl::Indices idx;
  crop.filter(idx);
  return idx;
}

}  // namespace pcl_vote3deep

#define PCL_INSTANTIATE_Vote3DeepDetector(T) \
  template class PCL_VOTE3DEEP_EXPORTS pcl_vote3deep::Vote3DeepDetector<T>;
#define PCL_INSTANTIATE_pointsInDetection(T)                                       \
  template PCL_VOTE3DEEP_EXPORTS pcl::Indices pcl_vote3deep::pointsInDetection<T>( \
      const typename pcl::PointCloud<T>::ConstPtr&, const pcl_vote3deep::Detection&);
