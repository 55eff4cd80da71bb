// Vote3DeepDetector: point cloud in, scored 3D boxes out (the paper's section III).
//
// The detector works in the sensor frame only: a cloud (and optionally indices) in, sensor-frame
// boxes out.  A camera view is an indices filter in front of it (kitti/camera_frustum_filter.h,
// feeding setIndices), KITTI result lines an adaptor behind it (kitti/kitti_results.h).
//
// Pipeline of detect():
//  1. the input (restricted to indices_, if set) is cropped to the crop volume;
//  2. for each of the N orientation bins (OrientationBins), the cloud is discretised at grid yaw
//     -theta_k into the 6-feature sparse grid (VoxelFeatureEstimation) -- once per bin, shared by
//     all class models of the same cell size;
//  3. every class network runs on each grid, and only the cells scoring above the class
//     threshold are kept (Network::forwardScores: no dense score grid);
//  4. of those, only local maxima of the score grid (3x3x3) go on (scoreLocalMaxima); each
//     becomes the class's fixed-size box (the size stored in the model),
//     centred on the cell centre with the bin's heading theta_k;
//  5. duplicates are pruned by greedy non-maximum suppression on the 3D boxes per class (rotated
//     ground-plane IoU by default, rotated 3D IoU on request; see setNmsOverlap), keeping at
//     most setMaxDetectionsPerClass per class;
//  6. the refinement each model file asks for (ModelMetadata::refinement; the bundled car model
//     the box fit, pedestrian and cyclist the centre refinement; set* below override it): the
//     box fitted to the faces the sensor sees (setBoxFit, detection/box_fit.h), or the heading
//     fitted to the points of its footprint within half a bin of theta_k (setHeadingRefinement,
//     detection/heading_refinement.h), and/or the bottom put on the local ground and the centre
//     onto its points across the line of sight (setCentreRefinement,
//     detection/centre_refinement.h).
// Results do not depend on the number of threads (tested).
//
// Threads: one detector per thread.  A detector holds the state of a run (the input cloud, the
// indices, the last timing), so two threads calling setInputCloud and detect() on one detector
// would mix their clouds; detect() throws std::runtime_error when another detect() of the same
// detector is running.  Detectors are cheap to copy (the models' networks are shared, read-only),
// so give each thread its own copy; detect() itself runs on setNumThreads threads.
#pragma once

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/box_fit.h"
#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/detection.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/detection/non_maximum_suppression.h"
#include "pcl_vote3deep/detection/orientation_bins.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/engine/sparse_voting_convolution.h"
#include "pcl_vote3deep/geometry/axis_aligned_box.h"
#include "pcl_vote3deep/geometry/box_size_prior.h"

namespace pcl_vote3deep {

/// Where the time of the last detect() went, and how sparse the networks ran.
struct DetectionTiming {
  double crop_ms = 0;      ///< cropping to the crop volume
  double features_ms = 0;  ///< discretisation + features, all orientations
  /// Network time per class, all orientations; a first layer run shared by several classes
  /// (Vote3DeepDetector::setShareFirstLayer) counts for each in proportion to its maps.
  std::map<std::string, double> class_ms;
  double shared_first_layer_ms = 0;  ///< the shared first layers' time (within class_ms)
  double nms_ms = 0;                 ///< NMS and refinements
  double total_ms = 0;               ///< wall time of detect()
  std::size_t input_points = 0;      ///< points after cropping
  std::size_t occupied_cells = 0;    ///< cells of the feature grid, summed over orientations
  std::size_t candidates = 0;        ///< cells above threshold before NMS
  /// Per class, per layer: output cells and non-zero fraction, summed (cells) / averaged
  /// (sparsity) over the orientations.
  std::map<std::string, std::vector<LayerStats>> layer_stats;
};

/** \brief Vote3Deep detector: cars, pedestrians and cyclists (or any class models) as oriented
 * 3D boxes with scores, from a pcl::PointCloud.
 *
 * \code
 * const std::string models = pcl_vote3deep::bundledModelDirectory();
 * pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
 * detector.addModel(pcl_vote3deep::loadModel(models + "/car.v3dmodel"));  // runs at its bins
 * detector.setInputCloud(cloud);
 * std::vector<pcl_vote3deep::Detection> detections;
 * detector.detect(detections);
 * \endcode
 * Like PCL's own classes, parameter setters reject invalid values with std::invalid_argument;
 * detect() on a missing cloud or with no model throws std::runtime_error naming the class, on
 * indices outside the cloud pcl::BadArgumentException (a pcl::PCLException) naming the index
 * and the cloud's size.  One detector per thread: detect() throws std::runtime_error while
 * another detect() of the same detector runs.
 */
template <typename PointT>
class Vote3DeepDetector : public pcl::PCLBase<PointT> {
 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::initCompute;
  using pcl::PCLBase<PointT>::deinitCompute;

 public:
  using Ptr = std::shared_ptr<Vote3DeepDetector<PointT>>;
  using ConstPtr = std::shared_ptr<const Vote3DeepDetector<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;

  /// NMS overlap of a class without a model.
  static constexpr double kDefaultNmsOverlap = 0.1;

  Vote3DeepDetector();

  /// Adds a class model (its metadata gives class, box, cell size, threshold, orientations)
  /// and applies the defaults of all models (configureFromModels): set overrides after the
  /// models.  Throws std::invalid_argument for a model without a network or with invalid
  /// metadata, a second model of the same class, or one whose orientation span differs from the
  /// other models'.
  void addModel(const Model& model);
  /// Replaces the models (all or none: on a throw the old ones stay) and applies their defaults.
  void setModels(const std::vector<Model>& models);
  const std::vector<Model>& getModels() const { return models_; }

  /// Applies every default the model files give, replacing earlier settings: each class's score
  /// threshold and NMS overlap (ModelMetadata::score_threshold, nms_overlap), the models' own
  /// orientation counts (setNumOrientations(0)), their orientation span (pi or 2 pi; a model
  /// trained over 2 pi runs over 2 pi) and each class's refinement after NMS
  /// (ModelMetadata::refinement): the classes of the heading refinement, the centre refinement
  /// and the box fit become those whose models ask for it, a box fit with the model's size prior
  /// (a box_fit class is in the heading refinement's list too: the box fit replaces it, and
  /// setBoxFit without the class leaves it).  A model without a refinement gets none (the apps
  /// give such files their class's default first: defaultRefinement,
  /// kitti/default_refinement.h).  Settings the metadata does not hold (NMS measure, crop
  /// volume, the refinements' margins and clearances, threads, the per-class limit) are left as
  /// they are.  addModel and setModels call it; set* calls after it override.
  void configureFromModels();

  /// Number of orientations N over the span (pi by default).  0 (the default) takes the
  /// largest orientation_bins of the models, and each model runs on the bins of its own
  /// orientation_bins where that count divides N (a model trained for 2 bins runs on bins 0 and
  /// 2 of 4: OrientationBins::isCoarseBin); n > 0 runs every model on all n bins.
  void setNumOrientations(int n);
  int getNumOrientations() const { return num_orientations_; }
  /// Orientation span: pi (headings modulo a half turn) or 2 pi.  Default: the models' (pi
  /// without a model).
  void setOrientationSpan(double span);
  double getOrientationSpan() const { return span_; }
  /// The bins detect() uses.
  OrientationBins orientationBins() const;
  /// Whether model `mi` (index into getModels()) runs on bin k of orientationBins().
  bool runsOnBin(std::size_t mi, int k) const;

  /// Score threshold for one class (default: its model's score_threshold).  Throws
  /// std::invalid_argument for a non-finite threshold or a class without a model (class names
  /// are case-sensitive: "car" is not "Car"); set it after the models.
  void setScoreThreshold(const std::string& class_name, float threshold);
  float getScoreThreshold(const std::string& class_name) const;

  /// NMS: maximum overlap between two kept detections of a class, one value for every class
  /// (default: each model's nms_overlap, 0.1 for the bundled models).  Throws
  /// std::invalid_argument outside [0, 1].
  void setNmsOverlap(double overlap);
  /// The NMS overlap of one class (kDefaultNmsOverlap for a class without a model).
  double getNmsOverlap(const std::string& class_name) const;
  /// What NMS measures the overlap on: the boxes' rotated ground-plane footprints (kBev,
  /// default) or their rotated 3D volumes (k3d).  kBev is the default because the score grid is
  /// 3D and one object scores at several heights: 3D IoU lets those stacked duplicates through
  /// (docs/detection.md), while footprints still keep objects behind each other apart, which is
  /// the point of NMS in 3D rather than in the image.
  void setNmsMeasure(NmsOverlap measure) { nms_measure_ = measure; }
  NmsOverlap getNmsMeasure() const { return nms_measure_; }
  /// At most this many detections per class after NMS, highest scores first (0: no limit;
  /// default 0).
  void setMaxDetectionsPerClass(int n);
  int getMaxDetectionsPerClass() const { return max_per_class_; }

  /// Crop volume in the sensor frame (inclusive), applied before discretisation.  Default:
  /// x, y in [-80, 80] m, z in [-3, 1] m: for a sensor 1.73 m above the road (kitti/), everything
  /// up to 2.7 m above it, the z range of VoxelNet and SECOND.  Points above z = 1 m reach no
  /// receptive field of an object centred below z = -0.1 m (the bundled models' fields are 2.2 m
  /// tall), so dropping them costs no detection and saves cells (what it saves:
  /// docs/detection.md, height crop).  Set it for other mounting heights.  Throws
  /// std::invalid_argument unless min < max on every axis (a zero or negative volume would
  /// silently detect nothing).
  void setCropBox(const Eigen::Vector3f& min_pt, const Eigen::Vector3f& max_pt);
  void getCropBox(Eigen::Vector3f& min_pt, Eigen::Vector3f& max_pt) const;

  /// How the score layer of class_name's model is searched for cells above the threshold
  /// (ScoreSearch, engine/sparse_voting_convolution.h): {1, 0} (the default) every cell, exact;
  /// {2, m} coarse to fine, the scores on a lattice of every second column first and then
  /// around the cells above threshold - m there (docs/detection.md: score search).  Throws
  /// std::invalid_argument for a stride outside [1, 64] or a negative or non-finite margin.
  void setScoreSearch(const std::string& class_name, const ScoreSearch& search);
  ScoreSearch getScoreSearch(const std::string& class_name) const;

  /// Full scale of the input clouds' intensities: they run over [0, full_scale] (1 for reflectance,
  /// the velodyne files of kitti/; 255 or 65535 for most other LiDAR drivers), or
  /// kAutoIntensityScale (the default) to choose it per cloud by chooseIntensityScale's rule
  /// (intensity_scale.h: the field's type, else the largest value; an ambiguous 0-100 cloud is
  /// refused).  detect() maps the intensities onto the models' scale
  /// (ModelMetadata::intensity_scale) and throws std::runtime_error naming the range seen if more
  /// than 1% of the points are off the cloud's scale; getLastIntensityScale() says what was chosen
  /// (intensityScaleNote gives the note to show once).  setIntensityScale(1) keeps clouds off the
  /// [0, 1] reflectance scale refused.  Throws std::invalid_argument for a negative or non-finite
  /// value.
  void setIntensityScale(float full_scale);
  float getIntensityScale() const { return intensity_scale_; }
  /// The full scale the input's intensity field type proves (typeFullScale, io/scalar_field.h:
  /// 255 for unsigned 8-bit, 65535 for unsigned 16-bit; CloudLoadStats::intensity_type_scale),
  /// or 0 (the default) for a float field, whose values decide.  Used with kAutoIntensityScale;
  /// set it with each setInputCloud.  Throws std::invalid_argument for a negative or non-finite
  /// value.
  void setIntensityFieldScale(float type_scale);
  float getIntensityFieldScale() const { return intensity_field_scale_; }
  /// The intensity scale the last detect() took the cloud on (scale 1, given, when it had no
  /// point in the crop volume or before any).
  const IntensityScaleChoice& getLastIntensityScale() const { return last_intensity_; }

  /// Heading refinement (not in the paper; default: the classes whose model asks for it or for
  /// the box fit, configureFromModels): after NMS, each detection of the given classes gets the
  /// heading within +- half a bin width of its bin's that best fits the points of its footprint
  /// (refineHeading, detection/heading_refinement.h): the points within `margin` m of the box's
  /// footprint, from `clearance` m above its bottom up to its top.  The heading is not wrapped: it
  /// stays on its bin's side of a half turn.  Meant for box-shaped classes (cars);
  /// docs/detection.md (heading refinement) has what it changes per class.  An empty list switches
  /// it off.  Throws std::invalid_argument for a margin or clearance outside [0, 10] m or a class
  /// without a model (set it after the models).
  void setHeadingRefinement(const std::vector<std::string>& classes, float margin = 0.4f,
                            float clearance = 0.3f);
  const std::vector<std::string>& getHeadingRefinement() const { return heading_.classes; }

  /// Principal-axis heading (not in the paper; default: the classes whose model asks for it,
  /// ModelRefinement::heading "principal_axis", configureFromModels): after NMS, each detection
  /// of the given classes gets its heading along the principal axis of its points (the box's
  /// centre and bottom stay: they are the centre refinement's), anywhere within a quarter turn of
  /// its bin's heading, where they are elongated enough (principalAxisHeading,
  /// detection/heading_refinement.h; else the bin's heading stays): the points within `margin` m
  /// of the square of the box's longer side around its centre and within the disc that side
  /// reaches (whatever its heading: a crossing object's points lie across the bin's box), from
  /// `clearance` m up to `top` m above the local ground (groundHeight of the points in a
  /// GroundRing around the box; else its bottom): for a cyclist the bicycle, a line seen from
  /// the side, not the rider, a blob from anywhere.  It runs before the centre refinement and
  /// replaces the heading refinement for its classes.  Meant for thin classes (cyclists);
  /// docs/detection.md (principal-axis heading) has what it changes.  An empty list switches it
  /// off.  Throws std::invalid_argument like setHeadingRefinement, and for a `top` outside
  /// [clearance, 10] m.
  void setPrincipalAxisHeading(const std::vector<std::string>& classes, float margin = 0.2f,
                               float clearance = 0.3f, float top = 0.9f);
  const std::vector<std::string>& getPrincipalAxisHeading() const {
    return principal_axis_.classes;
  }

  /// Centre refinement (not in the paper; default: the classes whose model asks for it,
  /// configureFromModels): after NMS (and after the heading refinement), each detection of the
  /// given classes has its bottom moved to the local ground
  /// (groundHeight of the points in a GroundRing around its footprint) and its centre moved
  /// across the sensor's line of sight onto the mean of the points of its footprint
  /// (refineCentreAcrossRay, detection/centre_refinement.h): the points within `margin` m of the
  /// footprint, from `clearance` m above its bottom up to its top.  The sensor is the input
  /// cloud's `sensor_origin_` (the origin for kitti/'s scans).  Meant for small, round classes
  /// (pedestrians, cyclists); docs/detection.md (centre refinement) has what it changes per
  /// class.  An empty list switches it off.  Throws std::invalid_argument for a margin
  /// or clearance outside [0, 10] m or a class without a model (set it after the models).
  void setCentreRefinement(const std::vector<std::string>& classes, float margin = 0.2f,
                           float clearance = 0.3f);
  const std::vector<std::string>& getCentreRefinement() const { return centre_.classes; }

  /// Box fit (not in the paper; default: the classes whose model asks for it,
  /// configureFromModels): after NMS, each detection of the given classes with a size prior
  /// (their model's box_fit prior, or setBoxFitPrior's: the apps give kitti/'s label sizes;
  /// other classes are left as they are) has its bottom put on the local ground (as the centre
  /// refinement does) and its heading, size and centre fitted to the points of its footprint
  /// (fitBox, detection/box_fit.h: the heading within +- half a bin as setHeadingRefinement,
  /// then the sides the sensor sees onto their points with that size prior): the points within
  /// `margin` m of the footprint, from `clearance` m above the ground up to the box's top plus
  /// `margin`.  It replaces the heading refinement for its classes (it starts with the same heading
  /// search).  Meant for cars; docs/detection.md (box fit) has what it changes.  An empty list
  /// switches it off. Throws std::invalid_argument for a margin or clearance outside [0, 10] m or
  /// a class without a model (set it after the models: "car" is not "Car").
  void setBoxFit(const std::vector<std::string>& classes, float margin = 0.4f,
                 float clearance = 0.3f);
  const std::vector<std::string>& getBoxFit() const { return box_fit_.classes; }
  /// The box fit's size prior of `class_name`, replacing its model's until the next
  /// configureFromModels (which gives each class whose model asks for the box fit that model's
  /// prior, and the others none).  The detector knows no data set's sizes: the apps give models
  /// without a prior KITTI's label convention (supplyDefaultBoxFitPriors,
  /// kitti/default_refinement.h).  Throws std::invalid_argument for a mean or sd that is not
  /// finite and > 0.
  void setBoxFitPrior(const std::string& class_name, const BoxSizePrior& prior);
  /// The box fit's size prior of `class_name`, or nullptr where it has none.
  const BoxSizePrior* getBoxFitPrior(const std::string& class_name) const;

  /// Threads (0: OpenMP's default).
  void setNumThreads(int n);
  int getNumThreads() const { return num_threads_; }

  /// Where the threads go.  kOrientations (default): the orientation passes' features, then
  /// their (orientation, class) networks, run in parallel, each single-threaded, the largest
  /// networks first (docs/detection.md, "Threads"); with a single network the engine's inner
  /// parallelism is used instead.  kEngine: passes one after another, each network layer
  /// parallel inside the engine.  detector_benchmark --engine-parallel compares the two.
  enum class Parallelism { kOrientations, kEngine };
  void setParallelism(Parallelism p) { parallelism_ = p; }
  Parallelism getParallelism() const { return parallelism_; }

  /// Whether the models that run on one orientation and whose first layers can be shared
  /// (SharedFirstLayer::compatible: same kernel, input channels and ReLU, long votes; the bundled
  /// three: 3x3x3, 6 features to 8 maps) run their first layers as one: the same detections,
  /// bitwise, in less time.  On by default;
  /// detector_benchmark --ab-shared-first-layer times both.
  void setShareFirstLayer(bool share) { share_first_layer_ = share; }
  bool getShareFirstLayer() const { return share_first_layer_; }

  /// Runs the detector on the input cloud.  Throws std::runtime_error (naming the class) if no
  /// cloud or no model is set or another detect() of this detector is running (one detector per
  /// thread), pcl::BadArgumentException for indices outside the cloud.  Any cloud gives a defined
  /// result: empty clouds, non-finite points (skipped) and points outside the crop volume give no
  /// detections.
  void detect(std::vector<Detection>& detections);

  /// Timing and sparsity of the last detect().
  const DetectionTiming& getLastTiming() const { return timing_; }

 private:
  /// The input, or a copy whose kept points' intensities are mapped onto the models' scale
  /// (setIntensityScale; the choice goes to last_intensity_); throws std::runtime_error if they
  /// are not on the cloud's scale.
  PointCloudConstPtr cloudOnModelScale(const pcl::Indices& kept);
  /// Indices of the finite input points (of indices_) inside the crop volume.
  pcl::Indices croppedIndices() const;
  /// Box fit, heading and centre refinement of the detections (setBoxFit,
  /// setHeadingRefinement, setPrincipalAxisHeading, setCentreRefinement) on the kept points.
  void refineBoxes(std::vector<Detection>& detections, const pcl::Indices& kept,
                   const OrientationBins& bins) const;
  /// The ground-plane points (x, y) of `kept` within `margin` of `box`'s footprint and from
  /// `clearance` above its bottom up to its top.
  void footprintPoints(const OrientedBox& box, float margin, float clearance,
                       const pcl::Indices& kept, std::vector<Eigen::Vector2f>& out) const;
  /// The same points in 3D, up to `top_margin` above the box's top.
  void footprintPoints(const OrientedBox& box, float margin, float clearance, float top_margin,
                       const pcl::Indices& kept, std::vector<Eigen::Vector3f>& out) const;
  /// One refinement's classes and footprint window (margin beyond the box, clearance above its
  /// bottom).
  struct Refinement {
    std::vector<std::string> classes;
    float margin = 0.0f, clearance = 0.0f;
    bool applies(const std::string& class_name) const;
  };
  /// `classes` with this footprint window; throws std::invalid_argument (naming `setter`) for a
  /// margin or clearance outside [0, 10] m or a class without a model.
  Refinement makeRefinement(const char* setter, const std::vector<std::string>& classes,
                            float margin, float clearance) const;
  /// Throws std::invalid_argument (naming `setter`) unless a model of `class_name` is set.
  void requireModelOf(const char* setter, const std::string& class_name) const;
  /// The heights of the points of `kept` in `ring` around `box`'s footprint.
  void ringHeights(const OrientedBox& box, const GroundRing& ring, const pcl::Indices& kept,
                   std::vector<float>& out) const;

  std::vector<Model> models_;
  std::map<std::string, float> thresholds_;
  std::map<std::string, double> nms_overlaps_;
  /// Per class, the box fit's size prior (configureFromModels, setBoxFitPrior).
  std::map<std::string, BoxSizePrior> box_fit_priors_;
  int num_orientations_ = 0;
  double span_ = kPi;
  NmsOverlap nms_measure_ = NmsOverlap::kBev;
  int max_per_class_ = 0;
  float intensity_scale_ = kAutoIntensityScale;
  float intensity_field_scale_ = 0.0f;
  IntensityScaleChoice last_intensity_;
  AxisAlignedBox crop_{Eigen::Vector3f(-80.0f, -80.0f, -3.0f), Eigen::Vector3f(80.0f, 80.0f, 1.0f)};
  std::map<std::string, ScoreSearch> score_searches_;
  int num_threads_ = 0;
  Refinement heading_{{}, 0.4f, 0.3f}, principal_axis_{{}, 0.2f, 0.3f}, centre_{{}, 0.2f, 0.3f},
      box_fit_{{}, 0.4f, 0.3f};
  float principal_axis_top_ = 0.9f;  ///< setPrincipalAxisHeading's top
  Parallelism parallelism_ = Parallelism::kOrientations;
  bool share_first_layer_ = true;
  DetectionTiming timing_;
  /// The cloud and indices of the running detect(), fixed at its start: a setInputCloud from
  /// elsewhere during a run does not change what the run reads.
  PointCloudConstPtr run_cloud_;
  /// Set while detect() runs (one detector per thread); a copy of the detector starts idle.
  struct BusyFlag {
    std::atomic<bool> busy{false};
    BusyFlag() = default;
    BusyFlag(const BusyFlag&) {}
    BusyFlag& operator=(const BusyFlag&) { return *this; }
  } busy_;
};

/// Indices of the points of `cloud` inside a detection's box (pcl::CropBox), e.g. to cut the
/// object out of the cloud with pcl::ExtractIndices.
template <typename PointT>
pcl::Indices pointsInDetection(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                               const Detection& detection);

}  // namespace pcl_vote3deep

#ifdef PCL_NO_PRECOMPILE
#include "pcl_vote3deep/detection/impl/vote3deep_detector.hpp"
#endif
