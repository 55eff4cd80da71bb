// pcl_vote3deep._core: the C++ side of the Python package (python/pcl_vote3deep/__init__.py
// wraps it).  It converts numpy arrays to clouds, calls the library and hands back what the
// library writes itself: detections as the detections JSON of detection/detection_json.h (the
// one mapping of a Detection), evaluations as kittiResultToJson, features as the VoxelFeature
// fields PCL registers, so the Python objects have exactly the fields of the files the apps
// write.  The GIL is released while the library computes.
#include <pcl/common/io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "model_directory.h"
#include "pcl_vote3deep/detection/detection_json.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/evaluation/evaluation_report.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/evaluation/label_frames.h"
#include "pcl_vote3deep/features/point_types.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace py = pybind11;

namespace pcl_vote3deep {
namespace python {

using Cloud = pcl::PointCloud<pcl::PointXYZI>;
using PointArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

/// An N x 4 float array (x, y, z, intensity per row) as a cloud; non-finite points are kept and
/// the cloud marked not dense, so the detector and the feature filter skip them as they skip
/// them in any cloud.  Throws std::invalid_argument (ValueError) for another shape.
Cloud::Ptr toCloud(const PointArray& points) {
  if (points.ndim() != 2 || points.shape(1) != 4)
    throw std::invalid_argument("points: expected an N x 4 array (x, y, z, intensity), got " +
                                std::to_string(points.ndim()) + " dimension(s)" +
                                (points.ndim() == 2
                                     ? " of " + std::to_string(points.shape(1)) + " columns"
                                     : std::string()));
  auto cloud = std::make_shared<Cloud>();
  const std::size_t n = static_cast<std::size_t>(points.shape(0));
  cloud->resize(n);
  const float* p = points.data();
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i, p += 4) {
    pcl::PointXYZI& q = (*cloud)[i];
    q.x = p[0];
    q.y = p[1];
    q.z = p[2];
    q.intensity = p[3];
    dense = dense && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  }
  cloud->width = static_cast<std::uint32_t>(n);
  cloud->height = 1;
  cloud->is_dense = dense;
  return cloud;
}

/// A cloud file (.bin, .pcd, .ply) as an N x 4 float32 array, read by loadPointCloud.
py::array_t<float> loadCloud(const std::string& path) {
  Cloud cloud;
  {
    py::gil_scoped_release release;
    loadPointCloud(path, cloud);
  }
  py::array_t<float> out({static_cast<py::ssize_t>(cloud.size()), py::ssize_t{4}});
  float* o = out.mutable_data();
  for (const pcl::PointXYZI& q : cloud) {
    *o++ = q.x;
    *o++ = q.y;
    *o++ = q.z;
    *o++ = q.intensity;
  }
  return out;
}

/// The models to run: the bundled ones (empty path), or what the apps' --models takes (a model
/// file, a vote3deep_train run folder, a folder of models: loadModelDirectory).
std::vector<Model> loadModels(const std::string& path, const std::vector<std::string>& classes) {
  return app::loadModelDirectory(path.empty() ? bundledModelDirectory() : path,
                                 std::set<std::string>(classes.begin(), classes.end()));
}

/// The detector as the apps configure it: the models' own defaults, then what was given.
class Detector {
 public:
  Detector(const std::vector<std::string>& model_paths, const std::vector<std::string>& classes,
           const std::optional<float>& intensity_scale, const std::optional<float>& threshold,
           int orientations, const std::optional<std::array<float, 6>>& crop, int threads) {
    std::vector<Model> models;
    if (model_paths.empty()) models = loadModels("", classes);
    for (const std::string& p : model_paths)
      for (Model& m : loadModels(p, classes)) models.push_back(std::move(m));
    detector_.setModels(models);
    if (orientations > 0) detector_.setNumOrientations(orientations);
    detector_.setNumThreads(threads);
    if (intensity_scale) detector_.setIntensityScale(*intensity_scale);
    if (crop) {
      const std::array<float, 6>& c = *crop;
      detector_.setCropBox(Eigen::Vector3f(c[0], c[1], c[2]), Eigen::Vector3f(c[3], c[4], c[5]));
    }
    if (threshold)
      for (const Model& m : models) detector_.setScoreThreshold(m.metadata.class_name, *threshold);
  }

  /// The detections of one cloud as the text of a detections file (detectionFrameToJson).
  std::string detectJson(const PointArray& points, const std::string& frame) {
    const Cloud::Ptr cloud = toCloud(points);
    DetectionFrame out{frame, {}};
    py::gil_scoped_release release;
    detector_.setInputCloud(cloud);
    detector_.detect(out.detections);
    return detectionFrameToJson(out);
  }

  std::vector<std::string> classes() const {
    std::vector<std::string> out;
    for (const Model& m : detector_.getModels()) out.push_back(m.metadata.class_name);
    return out;
  }
  float threshold(const std::string& class_name) const {
    return detector_.getScoreThreshold(class_name);
  }
  int orientations() const { return detector_.orientationBins().count(); }
  float intensityScale() const { return detector_.getIntensityScale(); }

 private:
  Vote3DeepDetector<pcl::PointXYZI> detector_;
};

/// The VoxelFeature fields PCL registers (x, y, z, then the six features), all float32.
std::vector<pcl::PCLPointField> featureFields() {
  std::vector<pcl::PCLPointField> fields = pcl::getFields<VoxelFeature>();
  for (const pcl::PCLPointField& f : fields)
    if (f.datatype != pcl::PCLPointField::FLOAT32 || f.count != 1)
      throw std::logic_error("VoxelFeature field " + f.name + " is not one float32");
  return fields;
}

std::vector<std::string> featureFieldNames() {
  std::vector<std::string> names;
  for (const pcl::PCLPointField& f : featureFields()) names.push_back(f.name);
  return names;
}

/// One row per occupied cell: the VoxelFeature fields (featureFieldNames) as floats.
py::array_t<float> cellFeatures(const PointArray& points, float cell_size, float yaw,
                                const std::optional<std::array<float, 6>>& crop, bool centroid) {
  const Cloud::Ptr cloud = toCloud(points);
  pcl::PointCloud<VoxelFeature> cells;
  {
    py::gil_scoped_release release;
    VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setCellSize(cell_size);
    vfe.setYaw(yaw);
    if (crop) {
      const std::array<float, 6>& c = *crop;
      vfe.setCropBox(Eigen::Vector3f(c[0], c[1], c[2]), Eigen::Vector3f(c[3], c[4], c[5]));
    }
    vfe.setInputCloud(cloud);
    vfe.computeFeatureCloud(
        cells, centroid ? VoxelFeatureLocation::Centroid : VoxelFeatureLocation::CellCenter);
  }
  const std::vector<pcl::PCLPointField> fields = featureFields();
  py::array_t<float> out(
      {static_cast<py::ssize_t>(cells.size()), static_cast<py::ssize_t>(fields.size())});
  float* o = out.mutable_data();
  for (const VoxelFeature& c : cells)
    for (const pcl::PCLPointField& f : fields)
      std::memcpy(o++, reinterpret_cast<const char*>(&c) + f.offset, sizeof(float));
  return out;
}

/// kittiResultToJson of the results folder against the label folder (frames: the split file's
/// ids, else every label file), as vote3deep_eval computes it.
std::string evaluateFolders(const std::string& labels, const std::string& results,
                            const std::string& split, const std::string& metric, bool loose,
                            int bootstrap, std::uint64_t seed) {
  py::gil_scoped_release release;
  std::vector<std::string> ids = split.empty() ? listLabelIds(labels) : readIdList(split);
  if (ids.empty()) throw IoError(split.empty() ? labels : split, "lists no frames to evaluate");
  const std::vector<FrameLabels> gt = loadLabelFrames(labels, ids, MissingLabelFile::kError);
  std::size_t found = 0;
  const std::vector<FrameLabels> res = loadResultFrames(results, ids, &found);
  if (found == 0)
    throw IoError(results, "none of the " + std::to_string(ids.size()) +
                               " ground-truth frames has a result file <id>.txt here");
  KittiEvaluator::Options opt;
  opt.loose_overlap = loose;
  opt.selectMetrics(metric);  // throws std::invalid_argument for another name
  opt.bootstrap.resamples = bootstrap;
  opt.bootstrap.seed = seed;
  return kittiResultToJson(KittiEvaluator(opt).evaluate(gt, res), -1);
}

}  // namespace python
}  // namespace pcl_vote3deep

PYBIND11_MODULE(_core, m) {
  using namespace pcl_vote3deep;
  using namespace pcl_vote3deep::python;
  m.doc() = "pcl_vote3deep's C++ library (use the pcl_vote3deep package, not this module)";
  py::register_exception<IoError>(m, "IoError", PyExc_OSError);
  py::register_exception<ModelFileError>(m, "ModelFileError", PyExc_OSError);
  // A bad models argument (two models of a class, a class without a model): ValueError.
  py::register_exception<app::UsageError>(m, "UsageError", PyExc_ValueError);
  m.attr("AUTO_INTENSITY_SCALE") = kAutoIntensityScale;
  m.def("bundled_model_directory", &bundledModelDirectory);
  m.def("load_cloud", &loadCloud, py::arg("path"));
  m.def("example_detection_json", [] {
    return detectionFrameToJson(DetectionFrame{"", {Detection{}}});
  });
  m.def("feature_field_names", &featureFieldNames);
  m.def("cell_features", &cellFeatures, py::arg("points"), py::arg("cell_size"), py::arg("yaw"),
        py::arg("crop"), py::arg("centroid"));
  m.def("evaluate_folders", &evaluateFolders, py::arg("labels"), py::arg("results"),
        py::arg("split"), py::arg("metric"), py::arg("loose"), py::arg("bootstrap"),
        py::arg("seed"));
  py::class_<Detector>(m, "Detector")
      .def(py::init<const std::vector<std::string>&, const std::vector<std::string>&,
                    const std::optional<float>&, const std::optional<float>&, int,
                    const std::optional<std::array<float, 6>>&, int>(),
           py::arg("models"), py::arg("classes"), py::arg("intensity_scale"), py::arg("threshold"),
           py::arg("orientations"), py::arg("crop"), py::arg("threads"))
      .def("detect_json", &Detector::detectJson, py::arg("points"), py::arg("frame"))
      .def_property_readonly("classes", &Detector::classes)
      .def("threshold", &Detector::threshold, py::arg("class_name"))
      .def_property_readonly("orientations", &Detector::orientations)
      .def_property_readonly("intensity_scale", &Detector::intensityScale);
}
