// Intensity scales: which range a cloud's intensities run over, and mapping them onto the range
// the models were trained on (ModelMetadata::intensity_scale; the bundled models': reflectance in
// [0, 1], the velodyne files of kitti/). Velodyne and Ouster drivers and most PCD writers give
// 0-255 or 0-65535; fed unchanged to models trained on [0, 1], they turn the mean-reflectance
// feature into nonsense and the detections into hundreds of false positives, so a cloud is mapped
// onto the models' scale when its scale is proven (by the field's type or by its values) and
// refused when it is not.
//
// The rule (chooseIntensityScale; the apps' --intensity-scale auto, the default, the library's
// default and the ROS node's alike):
//  - an unsigned 8-bit or 16-bit field proves 255 or 65535 (typeFullScale, io/scalar_field.h);
//  - values on [0, 1] (within the tolerances below) are on the reflectance scale (kitti/'s velodyne
//  files);
//  - otherwise the largest value decides: in (100, 255] (within the tolerance) 255, above that
//    up to 65535 65535; a largest value in (1, 100] is ambiguous (a 0-100 scale, or a dim 0-255
//    scene) and refused naming the value and both scales; negative values or values beyond 16
//    bits are refused naming the range seen, with no scale suggested (no scale fits them; a
//    wrong file layout is the likely cause).
// A given scale (setIntensityScale(S), --intensity-scale S) is strict: a cloud off it is refused.
#pragma once

#include <string>
#include <vector>

namespace pcl_vote3deep {

/// Vote3DeepDetector::setIntensityScale(kAutoIntensityScale): recognise the cloud's scale
/// (chooseIntensityScale) frame by frame.
constexpr float kAutoIntensityScale = 0.0f;

/// A cloud is on a scale S when at most this fraction of its intensities lie outside
/// [-kIntensityTolerance S, (1 + kIntensityTolerance) S]: a few outliers do not make a scale.
constexpr double kIntensityOutlierFraction = 0.01;
constexpr double kIntensityTolerance = 0.01;

/// The full scales autoIntensityScale recognises: reflectance in [0, 1] (kitti/),
/// 8-bit and 16-bit.
constexpr float kKnownIntensityScales[] = {1.0f, 255.0f, 65535.0f};

/// A largest value at most this (and above reflectance's 1) does not tell a 0-100 scale (Velodyne's
/// diffuse reflectivity, some PCD writers' percentages) from a dim 0-255 scene: auto refuses it.
constexpr float kAmbiguousIntensityMax = 100.0f;

/// What decided a cloud's intensity scale.
enum class IntensityScaleBasis {
  kGiven,      ///< the scale given (setIntensityScale(S), --intensity-scale S)
  kFieldType,  ///< auto: the field's type (unsigned 8 or 16 bits)
  kValues      ///< auto: the values (their largest, within the tolerances)
};

/// The scale chosen for one cloud.
struct IntensityScaleChoice {
  float scale = 1.0f;  ///< the cloud's full scale: its intensities run over [0, scale]
  IntensityScaleBasis basis = IntensityScaleBasis::kGiven;
  float largest = 0.0f;  ///< the largest finite intensity within the scale's tolerance (0 if none)
  bool operator==(const IntensityScaleChoice& o) const {
    return scale == o.scale && basis == o.basis;
  }
};

/// The scale of a cloud: `requested` if it is a scale (strict), else (kAutoIntensityScale) the
/// rule above with `type_scale` the full scale the field's type proves (0: none, a float or
/// wider field).  Throws std::runtime_error naming the range seen and the fix: the explicit
/// option and the library setter (setIntensityScale), both plausible scales for an ambiguous
/// cloud, none for negative or absurd values.  Empty input: `requested`, or 1 (auto; type_scale
/// if given).
IntensityScaleChoice chooseIntensityScale(const std::vector<float>& intensities, float requested,
                                          float type_scale = 0.0f);

/// The note to give once per run when auto chose a scale other than `model_scale`, e.g.
/// "intensity scale 255 chosen (largest value 212.5; auto): intensities divided by 255 onto the
/// models' [0, 1]; --intensity-scale 255 (library: setIntensityScale(255)) fixes it,
/// --intensity-scale 1 refuses clouds off the [0, 1] scale".  Empty when nothing is scaled or the
/// scale was given.
std::string intensityScaleNote(const IntensityScaleChoice& choice, float model_scale);

/// The smallest of kKnownIntensityScales the intensities lie on, by chooseIntensityScale's rule
/// for a float field.  Throws std::runtime_error as chooseIntensityScale.
float autoIntensityScale(const std::vector<float>& intensities);

/// Whether the intensities lie on [0, full_scale] (within the tolerances above).
bool onIntensityScale(const std::vector<float>& intensities, float full_scale);

/// "[min, max]" of the finite intensities ("[]" if none), as error messages give it.
std::string intensityRangeText(const std::vector<float>& intensities);

/// The factor that maps intensities of a cloud on scale cloud_scale (or kAutoIntensityScale)
/// onto model_scale: model_scale / chooseIntensityScale(intensities, cloud_scale).scale.
/// Throws as chooseIntensityScale.
float intensityFactor(const std::vector<float>& intensities, float cloud_scale, float model_scale);

/// Whether every finite intensity has the same value (and there are at least two): a field the
/// models' intensity features cannot use (it gives other detections without a word).
bool constantIntensity(const std::vector<float>& intensities);

}  // namespace pcl_vote3deep
