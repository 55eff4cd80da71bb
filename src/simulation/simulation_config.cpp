// SimulationConfig <-> JSON.  Layout (every key optional, defaults in simulation_config.h):
// { "sensor": {SensorParameters fields}, "scene": {SceneParameters fields, "class_mix": {...},
//   "layout_mix": {...}}, "labeling": {LabelingParameters fields}, "train_fraction": 0.8 }
#include "pcl_vote3deep/simulation/simulation_config.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

namespace {

using nlohmann::json;

// A table of named fields: one entry per key, reading and writing the value.
struct Field {
  std::function<void(const json&, const std::string&)> read;
  std::function<json()> write;
};
using FieldTable = std::map<std::string, Field>;

template <typename T>
Field field(T& v) {
  Field f;
  f.read = [&v](const json& j, const std::string& key) {
    if constexpr (std::is_same_v<T, bool>) {
      if (!j.is_boolean()) throw std::invalid_argument("'" + key + "' must be a boolean");
      v = j.get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!j.is_number_integer() || (std::is_unsigned_v<T> && j.get<long long>() < 0))
        throw std::invalid_argument("'" + key + "' must be an integer");
      v = j.get<T>();
    } else {
      if (!j.is_number()) throw std::invalid_argument("'" + key + "' must be a number");
      v = j.get<T>();
    }
  };
  f.write = [&v]() {
    if constexpr (std::is_floating_point_v<T>) {
      // Shortest decimal that reads back as the same float (0.8, not 0.800000011920929).
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.7g", static_cast<double>(v));
      for (int prec = 1; prec <= 9; ++prec) {
        std::snprintf(buf, sizeof(buf), "%.*g", prec, static_cast<double>(v));
        if (static_cast<T>(std::strtod(buf, nullptr)) == v) break;
      }
      return json(std::strtod(buf, nullptr));
    } else {
      return json(v);
    }
  };
  return f;
}

FieldTable sensorFields(SensorParameters& s) {
  return {{"mount_height", field(s.mount_height)},
          {"azimuth_steps", field(s.azimuth_steps)},
          {"upper_top_deg", field(s.upper_top_deg)},
          {"upper_bottom_deg", field(s.upper_bottom_deg)},
          {"lower_top_deg", field(s.lower_top_deg)},
          {"lower_bottom_deg", field(s.lower_bottom_deg)},
          {"elevation_offset_sigma_deg", field(s.elevation_offset_sigma_deg)},
          {"azimuth_offset_sigma_deg", field(s.azimuth_offset_sigma_deg)},
          {"max_range", field(s.max_range)},
          {"min_range", field(s.min_range)},
          {"range_noise_sigma", field(s.range_noise_sigma)},
          {"half_detection_range", field(s.half_detection_range)},
          {"detection_incidence_exponent", field(s.detection_incidence_exponent)},
          {"grazing_cutoff_deg", field(s.grazing_cutoff_deg)},
          {"base_dropout", field(s.base_dropout)},
          {"reflectance_gain", field(s.reflectance_gain)},
          {"incidence_exponent", field(s.incidence_exponent)},
          {"reflectance_falloff_range", field(s.reflectance_falloff_range)},
          {"reflectance_falloff_power", field(s.reflectance_falloff_power)},
          {"reflectance_noise", field(s.reflectance_noise)},
          {"laser_gain_sigma", field(s.laser_gain_sigma)},
          {"laser_offset_mean", field(s.laser_offset_mean)},
          {"laser_offset_sigma", field(s.laser_offset_sigma)},
          {"foliage_depth", field(s.foliage_depth)},
          {"calibration_seed", field(s.calibration_seed)}};
}

FieldTable classMixFields(ClassMix& c) {
  return {{"car", field(c.car)},
          {"van", field(c.van)},
          {"truck", field(c.truck)},
          {"pedestrian", field(c.pedestrian)},
          {"person_sitting", field(c.person_sitting)},
          {"cyclist", field(c.cyclist)},
          {"misc", field(c.misc)}};
}

FieldTable layoutMixFields(LayoutMix& l) {
  return {{"straight", field(l.straight)},
          {"crossing", field(l.crossing)},
          {"parking_rows", field(l.parking_rows)}};
}

FieldTable sceneFields(SceneParameters& s) {
  return {{"min_objects", field(s.min_objects)},
          {"max_objects", field(s.max_objects)},
          {"parked_fraction", field(s.parked_fraction)},
          {"parking_lane_occupancy", field(s.parking_lane_occupancy)},
          {"clutter_density", field(s.clutter_density)},
          {"tree_density", field(s.tree_density)},
          {"building_probability", field(s.building_probability)},
          {"open_fraction", field(s.open_fraction)},
          {"open_vegetation_density", field(s.open_vegetation_density)},
          {"backdrop_density", field(s.backdrop_density)},
          {"terrain_slope_sigma", field(s.terrain_slope_sigma)},
          {"terrain_undulation", field(s.terrain_undulation)},
          {"extent", field(s.extent)},
          {"sensor_tilt_sigma_deg", field(s.sensor_tilt_sigma_deg)},
          {"mount_height_sigma", field(s.mount_height_sigma)}};
}

FieldTable labelingFields(LabelingParameters& l) {
  return {{"visibility_samples", field(l.visibility_samples)},
          {"occlusion0_min_visible", field(l.occlusion0_min_visible)},
          {"occlusion1_min_visible", field(l.occlusion1_min_visible)},
          {"min_bbox_height", field(l.min_bbox_height)},
          {"min_points", field(l.min_points)},
          {"max_label_depth", field(l.max_label_depth)}};
}

void readTable(const json& j, FieldTable table, const std::string& path,
               const std::map<std::string, std::function<void(const json&, const std::string&)>>&
                   nested = {}) {
  if (!j.is_object()) throw std::invalid_argument("'" + path + "' must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = path.empty() ? it.key() : path + "." + it.key();
    auto f = table.find(it.key());
    if (f != table.end()) {
      f->second.read(it.value(), key);
      continue;
    }
    auto n = nested.find(it.key());
    if (n != nested.end()) {
      n->second(it.value(), key);
      continue;
    }
    throw std::invalid_argument("unknown key '" + key + "'");
  }
}

json writeTable(const FieldTable& table) {
  json j = json::object();
  for (const auto& [k, f] : table) j[k] = f.write();
  return j;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

void SimulationConfig::validate() const {
  const SensorParameters& s = sensor;
  require(s.mount_height > 0.0f && s.mount_height < 10.0f,
          "sensor.mount_height must be in (0, 10) m");
  require(s.azimuth_steps >= 16 && s.azimuth_steps <= 100000,
          "sensor.azimuth_steps must be in [16, 100000]");
  require(s.upper_top_deg > s.upper_bottom_deg && s.upper_bottom_deg >= s.lower_top_deg &&
              s.lower_top_deg > s.lower_bottom_deg && s.upper_top_deg < 90.0f &&
              s.lower_bottom_deg > -90.0f,
          "sensor elevations must decrease: upper_top > upper_bottom >= lower_top > lower_bottom");
  require(s.max_range > s.min_range && s.min_range >= 0.0f,
          "sensor.max_range must exceed sensor.min_range >= 0");
  require(s.range_noise_sigma >= 0.0f && s.elevation_offset_sigma_deg >= 0.0f &&
              s.azimuth_offset_sigma_deg >= 0.0f && s.reflectance_noise >= 0.0f,
          "sensor noise sigmas must be >= 0");
  require(s.half_detection_range > 0.0f, "sensor.half_detection_range must be > 0");
  require(s.detection_incidence_exponent >= 0.0f,
          "sensor.detection_incidence_exponent must be >= 0");
  require(s.grazing_cutoff_deg > 0.0f && s.grazing_cutoff_deg <= 90.0f,
          "sensor.grazing_cutoff_deg must be in (0, 90]");
  require(s.base_dropout >= 0.0f && s.base_dropout < 1.0f, "sensor.base_dropout must be in [0, 1)");
  require(s.reflectance_gain > 0.0f && s.reflectance_falloff_range > 0.0f &&
              s.reflectance_falloff_power > 0.0f && s.incidence_exponent >= 0.0f,
          "sensor reflectance parameters must be positive");
  require(s.laser_gain_sigma >= 0.0f && s.laser_gain_sigma <= 2.0f &&
              s.laser_offset_sigma >= 0.0f && std::abs(s.laser_offset_mean) <= 1.0f,
          "sensor.laser_gain_sigma must be in [0, 2], laser_offset_sigma >= 0, "
          "|laser_offset_mean| <= 1");
  require(s.foliage_depth >= 0.0f && s.foliage_depth <= 5.0f,
          "sensor.foliage_depth must be in [0, 5] m");
  const SceneParameters& p = scene;
  require(p.min_objects >= 0 && p.max_objects >= p.min_objects && p.max_objects <= 200,
          "scene.min_objects / max_objects must satisfy 0 <= min <= max <= 200");
  require(p.parked_fraction >= 0.0f && p.parked_fraction <= 1.0f,
          "scene.parked_fraction must be in [0, 1]");
  require(p.parking_lane_occupancy >= 0.0f && p.parking_lane_occupancy <= 1.0f,
          "scene.parking_lane_occupancy must be in [0, 1]");
  require(p.clutter_density >= 0.0f && p.clutter_density <= 20.0f,
          "scene.clutter_density must be in [0, 20]");
  require(p.tree_density >= 0.0f && p.tree_density <= 20.0f,
          "scene.tree_density must be in [0, 20]");
  require(p.building_probability >= 0.0f && p.building_probability <= 1.0f,
          "scene.building_probability must be in [0, 1]");
  require(p.open_fraction >= 0.0f && p.open_fraction <= 1.0f,
          "scene.open_fraction must be in [0, 1]");
  require(p.open_vegetation_density >= 0.0f && p.open_vegetation_density <= 50.0f,
          "scene.open_vegetation_density must be in [0, 50]");
  require(p.backdrop_density >= 0.0f && p.backdrop_density <= 20.0f,
          "scene.backdrop_density must be in [0, 20]");
  require(p.terrain_slope_sigma >= 0.0f && p.terrain_slope_sigma <= 0.3f,
          "scene.terrain_slope_sigma must be in [0, 0.3]");
  require(p.terrain_undulation >= 0.0f && p.terrain_undulation <= 10.0f,
          "scene.terrain_undulation must be in [0, 10] m");
  require(p.sensor_tilt_sigma_deg >= 0.0f && p.sensor_tilt_sigma_deg <= 5.0f,
          "scene.sensor_tilt_sigma_deg must be in [0, 5]");
  require(p.mount_height_sigma >= 0.0f && p.mount_height_sigma <= 0.3f,
          "scene.mount_height_sigma must be in [0, 0.3] m");
  require(p.extent >= 20.0f && p.extent <= 200.0f, "scene.extent must be in [20, 200] m");
  const ClassMix& c = p.class_mix;
  require(c.car >= 0 && c.van >= 0 && c.truck >= 0 && c.pedestrian >= 0 && c.person_sitting >= 0 &&
              c.cyclist >= 0 && c.misc >= 0 &&
              c.car + c.van + c.truck + c.pedestrian + c.person_sitting + c.cyclist + c.misc > 0,
          "scene.class_mix weights must be >= 0 with a positive sum");
  const LayoutMix& l = p.layout_mix;
  require(l.straight >= 0 && l.crossing >= 0 && l.parking_rows >= 0 &&
              l.straight + l.crossing + l.parking_rows > 0,
          "scene.layout_mix weights must be >= 0 with a positive sum");
  require(labeling.visibility_samples >= 1, "labeling.visibility_samples must be >= 1");
  require(labeling.occlusion0_min_visible >= labeling.occlusion1_min_visible &&
              labeling.occlusion1_min_visible >= 0.0f && labeling.occlusion0_min_visible <= 1.0f,
          "labeling occlusion thresholds must satisfy 0 <= occlusion1 <= occlusion0 <= 1");
  require(labeling.min_bbox_height >= 0.0f && labeling.min_points >= 0 &&
              labeling.max_label_depth > 0.0f,
          "labeling limits must be >= 0");
  require(train_fraction >= 0.0f && train_fraction <= 1.0f, "train_fraction must be in [0, 1]");
}

SimulationConfig parseSimulationConfig(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw IoError(source, std::string("invalid JSON: ") + e.what());
  }
  SimulationConfig c;
  try {
    readTable(
        j, {{"train_fraction", field(c.train_fraction)}}, "",
        {{"sensor",
          [&](const json& v, const std::string& k) { readTable(v, sensorFields(c.sensor), k); }},
         {"labeling", [&](const json& v,
                          const std::string& k) { readTable(v, labelingFields(c.labeling), k); }},
         {"scene", [&](const json& v, const std::string& k) {
            readTable(v, sceneFields(c.scene), k,
                      {{"class_mix",
                        [&](const json& w, const std::string& k2) {
                          readTable(w, classMixFields(c.scene.class_mix), k2);
                        }},
                       {"layout_mix", [&](const json& w, const std::string& k2) {
                          readTable(w, layoutMixFields(c.scene.layout_mix), k2);
                        }}});
          }}});
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw IoError(source, std::string("SimulationConfig: ") + e.what());
  } catch (const json::exception& e) {
    throw IoError(source, std::string("SimulationConfig: ") + e.what());
  }
  return c;
}

SimulationConfig loadSimulationConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open the simulation config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseSimulationConfig(ss.str(), path);
}

std::string simulationConfigToJson(const SimulationConfig& config) {
  SimulationConfig c = config;
  json j;
  j["sensor"] = writeTable(sensorFields(c.sensor));
  j["scene"] = writeTable(sceneFields(c.scene));
  j["scene"]["class_mix"] = writeTable(classMixFields(c.scene.class_mix));
  j["scene"]["layout_mix"] = writeTable(layoutMixFields(c.scene.layout_mix));
  j["labeling"] = writeTable(labelingFields(c.labeling));
  j["train_fraction"] = c.train_fraction;
  return j.dump(2);
}

}  // namespace pcl_vote3deep
