#include "pcl_vote3deep/detection/intensity_scale.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "pcl_vote3deep/common/number_text.h"

namespace pcl_vote3deep {

namespace {

/// The largest finite intensity at most (1 + tolerance) full_scale (0 if none): the largest
/// value of a cloud on that scale, its outliers left out.
float largestWithin(const std::vector<float>& intensities, float full_scale) {
  const double hi = (1 + kIntensityTolerance) * full_scale;
  float m = 0.0f;
  bool any = false;
  for (const float v : intensities)
    if (std::isfinite(v) && v <= hi) {
      m = any ? std::max(m, v) : v;
      any = true;
    }
  return m;
}

/// Whether more than the outlier fraction of the intensities are below -kIntensityTolerance
/// (negative on every scale, [0, 1] included).
bool mostlyNegative(const std::vector<float>& intensities) {
  std::size_t negative = 0;
  for (const float v : intensities)
    if (v < -kIntensityTolerance) ++negative;
  return static_cast<double>(negative) >
         kIntensityOutlierFraction * static_cast<double>(intensities.size());
}

std::string setterText(float scale) {
  return "--intensity-scale " + numberText(scale) + " (library: setIntensityScale(" +
         numberText(scale) + "))";
}

/// The refusal of intensities no full scale fits: negative, or beyond 16 bits.  No scale is
/// suggested: none would make them reflectances.
[[noreturn]] void throwNoScale(const std::vector<float>& intensities) {
  throw std::runtime_error(
      "intensity range seen " + intensityRangeText(intensities) + " is on no full scale (" +
      (mostlyNegative(intensities) ? "negative values" : "values beyond 65535") +
      "): no --intensity-scale makes these reflectances; check the cloud's fields and layout "
      "(a velodyne .bin holds 4 float32 per point: x, y, z, reflectance)");
}

[[noreturn]] void throwAmbiguous(const std::vector<float>& intensities, float largest) {
  throw std::runtime_error(
      "intensity range seen " + intensityRangeText(intensities) + ": its largest value " +
      numberText(largest) + " fits a 0-" + numberText(kAmbiguousIntensityMax) +
      " scale and a dim 0-255 scene alike, so auto does not guess; give the cloud's full scale: " +
      setterText(kAmbiguousIntensityMax) + " or " + setterText(255.0f));
}

/// The auto rule for a field whose type proves no scale.
IntensityScaleChoice chooseByValues(const std::vector<float>& intensities) {
  IntensityScaleChoice c;
  c.basis = IntensityScaleBasis::kValues;
  if (mostlyNegative(intensities)) throwNoScale(intensities);
  for (const float s : kKnownIntensityScales) {
    if (!onIntensityScale(intensities, s)) continue;
    c.scale = s;
    c.largest = largestWithin(intensities, s);
    if (s > 1.0f && c.largest <= kAmbiguousIntensityMax) throwAmbiguous(intensities, c.largest);
    return c;
  }
  throwNoScale(intensities);
}

}  // namespace

bool onIntensityScale(const std::vector<float>& intensities, float full_scale) {
  const double lo = -kIntensityTolerance * full_scale, hi = (1 + kIntensityTolerance) * full_scale;
  std::size_t outside = 0;
  for (const float v : intensities)
    if (v < lo || v > hi) ++outside;  // NaN compares false: not counted
  return static_cast<double>(outside) <=
         kIntensityOutlierFraction * static_cast<double>(intensities.size());
}

std::string intensityRangeText(const std::vector<float>& intensities) {
  bool any = false;
  float lo = 0.0f, hi = 0.0f;
  for (const float v : intensities) {
    if (!std::isfinite(v)) continue;
    lo = any ? std::min(lo, v) : v;
    hi = any ? std::max(hi, v) : v;
    any = true;
  }
  return any ? "[" + numberText(lo) + ", " + numberText(hi) + "]" : "[]";
}

IntensityScaleChoice chooseIntensityScale(const std::vector<float>& intensities, float requested,
                                          float type_scale) {
  IntensityScaleChoice c;
  if (requested != kAutoIntensityScale) {
    c.scale = requested;
    c.basis = IntensityScaleBasis::kGiven;
  } else if (type_scale > 0.0f) {
    c.scale = type_scale;
    c.basis = IntensityScaleBasis::kFieldType;
  } else if (!intensities.empty()) {
    return chooseByValues(intensities);
  } else {
    c.basis = IntensityScaleBasis::kValues;
  }
  if (intensities.empty()) return c;
  if (!onIntensityScale(intensities, c.scale)) {
    // What to suggest: the scale auto would choose, both plausible ones when it is ambiguous,
    // none when no scale fits.
    IntensityScaleChoice fix;
    try {
      fix = chooseByValues(intensities);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + " (scale given: " + numberText(c.scale) +
                               ")");
    }
    throw std::runtime_error(
        "intensity range seen " + intensityRangeText(intensities) + " is not on the scale " +
        (c.basis == IntensityScaleBasis::kFieldType ? "its field's type proves" : "given") +
        " [0, " + numberText(c.scale) + "]" + (c.scale == 1.0f ? " (reflectance)" : "") +
        "; give the cloud's full scale: " + setterText(fix.scale) + ", or auto");
  }
  c.largest = largestWithin(intensities, c.scale);
  return c;
}

std::string intensityScaleNote(const IntensityScaleChoice& c, float model_scale) {
  if (c.basis == IntensityScaleBasis::kGiven || c.scale == model_scale) return "";
  const std::string why =
      c.basis == IntensityScaleBasis::kFieldType
          ? std::string(c.scale == 255.0f ? "an unsigned 8-bit" : "an unsigned 16-bit") + " field"
          : "largest value " + numberText(c.largest);
  return "intensities taken as [0, " + numberText(c.scale) + "] (" + why +
         "; --intensity-scale auto, the default) and mapped onto the models' [0, " +
         numberText(model_scale) + "]: " + setterText(c.scale) + " fixes the scale, " +
         setterText(model_scale) +
         " refuses clouds off the models' scale (docs/input_conventions.md)";
}

float autoIntensityScale(const std::vector<float>& intensities) {
  return chooseIntensityScale(intensities, kAutoIntensityScale).scale;
}

float intensityFactor(const std::vector<float>& intensities, float cloud_scale, float model_scale) {
  return model_scale / chooseIntensityScale(intensities, cloud_scale).scale;
}

bool constantIntensity(const std::vector<float>& intensities) {
  bool any = false;
  float first = 0.0f;
  std::size_t n = 0;
  for (const float v : intensities) {
    if (!std::isfinite(v)) continue;
    if (any && v != first) return false;
    first = v;
    any = true;
    ++n;
  }
  return n >= 2;
}

}  // namespace pcl_vote3deep
