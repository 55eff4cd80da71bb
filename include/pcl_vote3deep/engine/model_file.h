// Model files: a trained Vote3Deep network -- architecture, weights and metadata (class, cell
// size, fixed box, orientation bins, score threshold, training provenance) -- in one versioned,
// checksummed binary file.  Loading validates everything and reports problems as
// ModelFileError naming the file.
//
// Format, version 1 (all integers and floats little-endian):
//   offset 0   8 bytes   magic "V3DMODEL"
//   offset 8   uint32    format version (1)
//   offset 12  uint32    H = length of the JSON header in bytes (1 .. 16 MiB)
//   offset 16  H bytes   UTF-8 JSON header:
//     { "format": "vote3deep-model",
//       "architecture": { "name": "B", "input_channels": 6,
//                         "layers": [ { "kernel": [3, 3, 3], "in_channels": 6,
//                                       "out_channels": 8, "relu": true }, ... ] },
//       "metadata": { "class_name": "Car", "cell_size": 0.2,
//                     "box": { "length": 4.5, "width": 1.9, "height": 1.7 },
//                     "orientation_bins": 8, "score_threshold": 0.0,
//                     "orientation_span": 3.14159, "nms_overlap": 0.1,   (optional)
//                     "features": "vote3deep-6",                         (optional)
//                     "intensity_scale": 1.0,                            (optional)
//                     "refinement": { "method": "box_fit",               (optional)
//                                     "size_prior": { "length": { "mean": 3.88, "sd": 0.41 },
//                                                     "width": {...}, "height": {...} },
//                                     "heading": "principal_axis" },         (optional)
//                     "score_search": { "stride": 3, "margin": 1.0,           (optional)
//                                       "stride_y": 2 },                   (optional: 1)
//                     "provenance": "<free text, e.g. a JSON string of the training run>" },
//       "parameter_count": P }
//   then       uint64    P again (must match the header and the architecture)
//   then       P float32 parameters, per layer: weights (SparseVotingConvolution layout), biases
//   last       uint32    CRC-32 (IEEE 802.3 polynomial, as zlib's crc32) of all preceding bytes
// The file ends right after the checksum.  Loading rejects: bad magic, unknown version, bad or
// truncated header, JSON that does not follow the schema (types, odd positive kernels, channel
// chaining, linear 1-channel score layer), parameter-count mismatch, truncation, trailing bytes,
// checksum mismatch (also when the damage makes the header unreadable), non-finite parameters,
// positive biases and values outside the bounds of kModelBounds (a crafted file with a valid
// checksum cannot make the detector run at absurd cell sizes or scores).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/network.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/geometry/box_size_prior.h"

namespace pcl_vote3deep {

/// The input features a model was trained on: VoxelFeatureEstimation's 6 channels (occupancy,
/// mean and variance of reflectance, c_linear, c_planar, c_scatter) at metadata.cell_size.
constexpr const char* kVoxelFeatureDefinition = "vote3deep-6";

/// What a model file may hold; anything outside is refused naming the field.  Wide enough for
/// any real sensor and class, narrow enough that a loaded model gives finite, sane scores.
struct ModelBounds {
  float min_cell_size = 0.01f, max_cell_size = 10.0f;  ///< metres
  float max_box_size = 100.0f;                         ///< metres, each box dimension
  float max_abs_score_threshold = 1e6f;
  float max_abs_parameter = 1e4f;  ///< weights and biases (trained ones are of order 1)
  float min_intensity_scale = 1e-3f, max_intensity_scale = 1e6f;
};
constexpr ModelBounds kModelBounds{};

/// Reflectance in [0, 1] (the velodyne files of kitti/): the intensity scale the bundled models
/// were trained on, and the default of files without the key.
constexpr float kReflectanceIntensityScale = 1.0f;

/// What a model's detections get after NMS (Vote3DeepDetector::configureFromModels; not in the
/// paper): nothing (the paper's box), the heading fitted to their points (kHeading,
/// detection/heading_refinement.h), the centre moved onto them across the line of sight
/// (kCentre, detection/centre_refinement.h), or the whole box fitted to the faces the sensor sees
/// with a size prior (kBoxFit, detection/box_fit.h; it starts with the heading search).
enum class BoxRefinement { kNone, kHeading, kCentre, kBoxFit };

/// The method's name in model files and on command lines: "none", "heading", "centre", "box_fit".
const char* boxRefinementName(BoxRefinement method);
/// The method named `name` (as boxRefinementName spells it); throws std::invalid_argument naming
/// `field` and the name otherwise.
BoxRefinement parseBoxRefinement(const std::string& name, const std::string& field);

/// Where a model's detections get their heading after NMS: their bin's (kBin, the paper's), the
/// L-shape closeness search within +- half a bin (kCloseness: the heading refinement, and the box
/// fit's start), or the principal axis of their points anywhere in the span where they are
/// elongated, for thin objects (kPrincipalAxis: principalAxisHeading in
/// detection/heading_refinement.h).
enum class HeadingMethod { kBin, kCloseness, kPrincipalAxis };

/// The method's name in model files and on command lines: "bin", "closeness", "principal_axis".
const char* headingMethodName(HeadingMethod method);
/// The method named `name`; throws std::invalid_argument naming `field` and the name otherwise.
HeadingMethod parseHeadingMethod(const std::string& name, const std::string& field);

/// The refinement a model asks for: the method and, for kBoxFit only, the fit's size prior (every
/// mean and spread finite and > 0; all zero for the other methods), and where the heading comes
/// from.
struct ModelRefinement {
  ModelRefinement() = default;
  ModelRefinement(BoxRefinement m, const BoxSizePrior& prior = BoxSizePrior(),
                  std::optional<HeadingMethod> h = std::nullopt)
      : method(m), size_prior(prior), heading(h) {}

  BoxRefinement method = BoxRefinement::kNone;
  BoxSizePrior size_prior;
  /// The heading; nullopt (files without the key): the method's own (headingMethod()).  Refused
  /// where it contradicts the method: kBin with kHeading, anything but kCloseness with kBoxFit
  /// (the box fit starts with the closeness search).
  std::optional<HeadingMethod> heading;

  /// `heading`, else the method's own: kCloseness for kHeading and kBoxFit, kBin otherwise.
  HeadingMethod headingMethod() const {
    if (heading) return *heading;
    return method == BoxRefinement::kHeading || method == BoxRefinement::kBoxFit
               ? HeadingMethod::kCloseness
               : HeadingMethod::kBin;
  }
};

/// Why r.heading contradicts r.method (kBin with kHeading, anything but kCloseness with kBoxFit),
/// or "" where it does not (or is unset).
std::string headingContradiction(const ModelRefinement& r);

/// Everything about a model that is not a weight.  The keys orientation_span, nms_overlap,
/// features, intensity_scale, output_box and refinement are optional on read (files written
/// before them load with the defaults).
struct ModelMetadata {
  std::string class_name = "Car";
  float cell_size = kDefaultCellSize;  ///< metres
  ObjectBox box;  ///< fixed box l x w x h in metres (no default: 0 x 0 x 0 is refused)
  /// The box each detection reports (its size in the result lines of kitti/kitti_results.h, NMS and
  /// the image box), if it differs from `box`; 0 x 0 x 0 (default, and absent in older files) =
  /// `box`.  The fixed 95th-percentile box sets the receptive field and the training crops (paper
  /// section III), but reported at that size a perfectly placed car box overlaps its label's image
  /// box by less than 0.7 for most cars (docs/detection.md, "The reported box"), so the trainer
  /// stores the labels' median size here.
  ObjectBox output_box;
  int orientation_bins = 8;       ///< N orientations the detector runs the network at
  float orientation_span = kPiF;  ///< rad the N bins span: pi (default) or 2 pi
  float score_threshold = 0.0f;   ///< detection threshold on the score
  float nms_overlap = 0.1f;       ///< NMS: maximum 3D IoU of two kept detections
  std::string features = kVoxelFeatureDefinition;  ///< input feature definition
  /// Full scale of the intensities the model was trained on: they ran over [0, intensity_scale]
  /// (1: reflectance in [0, 1], kReflectanceIntensityScale).  The detector maps a cloud of another
  /// scale onto it (Vote3DeepDetector::setIntensityScale) and refuses one clearly off it.
  float intensity_scale = kReflectanceIntensityScale;
  /// The refinement after NMS its detections get.  nullopt (the default, and files written
  /// before the key): the detector chooses by class name as the apps did before model files
  /// carried it (modelRefinement, detection/model_refinement.h).
  std::optional<ModelRefinement> refinement;
  /// How the detector searches the score layer (ScoreSearch, engine/sparse_voting_convolution.h):
  /// a deployment setting like orientation_bins.  nullopt (the default, and files written before
  /// the key): every cell, exact.  Stride in [1, 64], margin finite in [0, 1e6].
  std::optional<ScoreSearch> score_search;
  std::string provenance;  ///< free text / JSON describing the training run

  /// output_box if set, else box.
  const ObjectBox& detectionBox() const { return output_box.length > 0.0f ? output_box : box; }
};

/// A loaded model.
struct Model {
  ModelMetadata metadata;
  Network::Ptr network;
};

/// Error in a model file: message names the file and the problem.
class ModelFileError : public std::runtime_error {
 public:
  ModelFileError(const std::string& file, const std::string& message)
      : std::runtime_error(file + ": " + message), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// Current format version written by saveModel().
constexpr std::uint32_t kModelFormatVersion = 1;

/// Serialises net + metadata in the format above.  Throws std::invalid_argument if the
/// metadata is invalid (non-positive cell size or box, orientation_bins < 1, non-finite values,
/// values outside kModelBounds, a box fit without a positive size prior or another refinement
/// with one, a heading method that contradicts the refinement's) or a parameter is non-finite, too
/// large or a bias positive.
std::vector<std::uint8_t> serializeModel(const Network& net, const ModelMetadata& metadata);
/// Parses and validates bytes; `source` names the file in error messages.
Model parseModel(const std::vector<std::uint8_t>& bytes, const std::string& source);

/// Writes the model file (throws ModelFileError if it cannot be written).
void saveModel(const std::string& path, const Network& net, const ModelMetadata& metadata);
/// Reads and validates a model file (throws ModelFileError, also for a folder or a missing
/// file).
Model loadModel(const std::string& path);

/// CRC-32 (IEEE) of bytes, the model file's checksum.
std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0);

}  // namespace pcl_vote3deep
