// Intensity scales: which range a cloud's intensities run over, and mapping them onto the range
// the models were trained on (ModelMetadata::intensity_scale; the bundled models': reflectance in
// [0, 1], the velodyne files of kitti/). Velodyne and Ouster drivers and most PCD writers give
// 0-255 or 0-65535; fed unchanged to models trained on [0, 1], they turn the mean-reflectance
// feature into nonsense and the detections into hundreds of false positives, so a cloud clearly off
// the models' scale is refused rather than detected on.
#pragma once

#include <string>
#include <vector>

namespace pcl_vote3deep {

/// Vote3DeepDetector::setIntensityScale(kAutoIntensityScale): recognise the cloud's scale
/// (autoIntensityScale) frame by frame.
constexpr float kAutoIntensityScale = 0.0f;

/// A cloud is on a scale S when at most this fraction of its intensities lie outside
/// [-kIntensityTolerance S, (1 + kIntensityTolerance) S]: a few outliers do not make a scale.
constexpr double kIntensityOutlierFraction = 0.01;
constexpr double kIntensityTolerance = 0.01;

/// The full scales autoIntensityScale recognises: reflectance in [0, 1] (kitti/),
/// 8-bit and 16-bit.
constexpr float kKnownIntensityScales[] = {1.0f, 255.0f, 65535.0f};

/// The smallest of kKnownIntensityScales the intensities lie on.  Throws std::runtime_error
/// naming the range seen if they lie on none (negative or beyond 16 bits).
float autoIntensityScale(const std::vector<float>& intensities);

/// Whether the intensities lie on [0, full_scale] (within the tolerances above).
bool onIntensityScale(const std::vector<float>& intensities, float full_scale);

/// "[min, max]" of the finite intensities ("[]" if none), as error messages give it.
std::string intensityRangeText(const std::vector<float>& intensities);

/// The factor that maps intensities of a cloud on scale cloud_scale (or kAutoIntensityScale)
/// onto model_scale: model_scale / cloud_scale.  Throws std::runtime_error naming the range seen,
/// the models' scale and the fix (the library setter and the apps' --intensity-scale) if the
/// intensities are not on cloud_scale.  Empty input: factor of cloud_scale (1 for auto).
float intensityFactor(const std::vector<float>& intensities, float cloud_scale, float model_scale);

}  // namespace pcl_vote3deep
