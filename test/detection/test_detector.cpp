// Vote3DeepDetector: the orientation convention end to end (synthetic objects at known
// headings), the grid mapping, indices, model defaults, robustness on hostile clouds, thread
// independence.  No KITTI type: the detector works in the sensor frame only.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "common/detection_test_support.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::addSolidBox;
using pcl_vote3deep::test::carAt;
using pcl_vote3deep::test::templateModel;

namespace {
const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";

pcl::PointCloud<pcl::PointXYZI>::Ptr objectCloud(const std::vector<OrientedBox>& boxes) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  for (const OrientedBox& b : boxes) addSolidBox(*cloud, b);
  return cloud;
}

std::vector<Detection> run(Vote3DeepDetector<pcl::PointXYZI>& det,
                           const pcl::PointCloud<pcl::PointXYZI>::Ptr& cloud) {
  det.setInputCloud(cloud);
  std::vector<Detection> out;
  det.detect(out);
  return out;
}
}  // namespace

TEST(OrientationBins, ConventionWrittenOnce) {
  const OrientationBins bins(4, kPi);
  EXPECT_DOUBLE_EQ(bins.width(), kPi / 4);
  EXPECT_DOUBLE_EQ(bins.heading(1), kPi / 4);
  EXPECT_DOUBLE_EQ(bins.gridYaw(1), -kPi / 4);
  EXPECT_EQ(bins.binOf(0.1), 0);
  EXPECT_EQ(bins.binOf(kPi / 4 + 0.3), 1);
  EXPECT_EQ(bins.binOf(kPi - 0.1), 0);  // a half turn is the same bin (span pi)
  EXPECT_EQ(bins.binOf(-kPi / 4), 3);   // -45 deg == 135 deg
  EXPECT_EQ(bins.binOf(kPi + kPi / 4), 1);
  EXPECT_NEAR(bins.residual(kPi / 4 + 0.3), 0.3, 1e-12);
  EXPECT_NEAR(bins.residual(-0.1), -0.1, 1e-12);
  const OrientationBins full(8, kTwoPi);
  EXPECT_EQ(full.binOf(kPi), 4);  // span 2 pi keeps the direction
  EXPECT_THROW(OrientationBins(0), std::invalid_argument);
  EXPECT_THROW(OrientationBins(4, 1.0), std::invalid_argument);
}

TEST(GridFrame, AgreesWithTheFeatureFilterOnARealFrame) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  loadPointCloud(kSample + "/velodyne/000000.bin", *cloud);
  for (float yaw : {0.0f, 0.3f, -1.2f, 2.5f}) {
    VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setInputCloud(cloud);
    vfe.setYaw(yaw);
    SparseFeatureGrid grid;
    vfe.computeFeatureGrid(grid);
    std::size_t checked = 0;
    std::vector<char> hit(grid.size(), 0);
    for (const auto& p : cloud->points) {
      const CellCoord c = grid.cellOf(p.getVector3fMap());
      const std::int64_t row = grid.find(c);
      ASSERT_GE(row, 0) << "yaw " << yaw << ": point maps to an unoccupied cell";
      hit[static_cast<std::size_t>(row)] = 1;
      ++checked;
      // The cell's centre maps back within half a cell diagonal of the point.
      EXPECT_LT((grid.cellCenter(c) - p.getVector3fMap()).norm(), 0.18f);
    }
    EXPECT_EQ(std::count(hit.begin(), hit.end(), 1), static_cast<long>(grid.size()));
    EXPECT_GT(checked, 100000u);
  }
}

// The convention end to end: an elongated object at heading theta is found in the bin of theta,
// centred on the object, with the bin's heading as its box yaw.
TEST(Vote3DeepDetector, FindsSyntheticObjectsAtKnownHeadings) {
  const int n_bins = 12;
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.addModel(templateModel("Car", 4.0f, 1.6f, 1.4f, n_bins, 500.0f));
  det.setNumThreads(2);
  const OrientationBins bins = det.orientationBins();
  ASSERT_EQ(bins.count(), n_bins);
  for (int k = 0; k < n_bins; ++k) {
    const float heading = static_cast<float>(bins.heading(k) + 0.02);
    const OrientedBox truth = carAt(12.0f, -4.0f, heading);
    const auto dets = run(det, objectCloud({truth}));
    ASSERT_FALSE(dets.empty()) << "bin " << k;
    const Detection& best = dets.front();
    EXPECT_EQ(best.class_name, "Car");
    EXPECT_EQ(best.orientation_bin, k) << "heading " << heading;
    EXPECT_NEAR(best.box.yaw, bins.heading(k), 1e-6);
    EXPECT_LT((best.box.center() - truth.center()).norm(), 0.3f) << "bin " << k;
    EXPECT_GT(overlap3d(best.box, truth), 0.5);
    // The same object turned by a half turn lands in the same bin (span pi).
    const auto flipped = run(det, objectCloud({carAt(12.0f, -4.0f, heading + kPi)}));
    ASSERT_FALSE(flipped.empty());
    EXPECT_EQ(flipped.front().orientation_bin, k);
  }
}

TEST(Vote3DeepDetector, DetectionsReportTheModelsOutputBox) {
  Vote3DeepDetector<pcl::PointXYZI> det;
  Model m = templateModel("Car", 4.0f, 1.6f, 1.4f, 8, 300.0f);
  const OrientedBox truth = carAt(10.0f, 3.0f, 0.0f);
  det.addModel(m);
  const auto a = run(det, objectCloud({truth}));
  ASSERT_FALSE(a.empty());
  EXPECT_FLOAT_EQ(a.front().box.length, m.metadata.box.length);  // no output box: the fixed box
  m.metadata.output_box = ObjectBox{3.6f, 1.5f, 1.3f};
  Vote3DeepDetector<pcl::PointXYZI> det2;
  det2.addModel(m);
  const auto b = run(det2, objectCloud({truth}));
  ASSERT_EQ(b.size(), a.size());
  EXPECT_FLOAT_EQ(b.front().box.length, 3.6f);
  EXPECT_FLOAT_EQ(b.front().box.width, 1.5f);
  EXPECT_FLOAT_EQ(b.front().box.height, 1.3f);
  // Same place and score: the output box changes what is reported, not what is found.
  EXPECT_FLOAT_EQ(b.front().score, a.front().score);
  EXPECT_LT((b.front().box.center() - a.front().box.center()).norm(), 1e-5f);
}

TEST(Vote3DeepDetector, EachModelRunsOnTheBinsItWasTrainedFor) {
  // A car model for 4 bins beside a pedestrian model for 2: the pass runs 4 bins, the
  // pedestrian network only on bins 0 and 2 (headings 0 and 90 degrees), unless N is set.
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.addModel(templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 300.0f));
  det.addModel(templateModel("Pedestrian", 0.6f, 0.6f, 1.6f, 2, 5.0f));
  ASSERT_EQ(det.orientationBins().count(), 4);
  EXPECT_TRUE(det.orientationBins().isCoarseBin(2, 2));
  EXPECT_FALSE(det.orientationBins().isCoarseBin(1, 2));
  EXPECT_FALSE(det.orientationBins().isCoarseBin(0, 3));  // 3 does not divide 4
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(det.runsOnBin(0, k)) << k;
    EXPECT_EQ(det.runsOnBin(1, k), k % 2 == 0) << k;
  }
  EXPECT_FALSE(det.runsOnBin(2, 0));  // no such model
  const auto cloud = objectCloud({carAt(12.0f, -4.0f, 0.0f)});
  addSolidBox(*cloud,
              OrientedBox::fromCenter(Eigen::Vector3f(8.0f, 5.0f, -0.8f), 0.6f, 0.6f, 1.6f, 0.0f));
  const auto dets = run(det, cloud);
  int car_bins = 0, ped = 0;
  bool ped_found = false;
  for (const Detection& d : dets) {
    if (d.class_name == "Car") ++car_bins;
    if (d.class_name != "Pedestrian") continue;
    ++ped;
    ped_found |= (d.box.center().head<2>() - Eigen::Vector2f(8.0f, 5.0f)).norm() < 0.3f;
    EXPECT_EQ(d.orientation_bin % 2, 0) << "a 2-bin model reported bin " << d.orientation_bin;
  }
  EXPECT_TRUE(ped_found);
  EXPECT_GT(car_bins, 0);
  // The pedestrian network saw exactly what it sees alone at its own 2 bins.
  Vote3DeepDetector<pcl::PointXYZI> alone;
  alone.addModel(templateModel("Pedestrian", 0.6f, 0.6f, 1.6f, 2, 5.0f));
  const auto ped_alone = run(alone, cloud);
  EXPECT_EQ(alone.getLastTiming().layer_stats.at("Pedestrian")[0].cells_in,
            det.getLastTiming().layer_stats.at("Pedestrian")[0].cells_in);
  int ped_alone_count = 0;
  for (const Detection& d : ped_alone) ped_alone_count += d.class_name == "Pedestrian";
  EXPECT_EQ(ped_alone_count, ped);
  // An explicit N runs every model on every bin.
  det.setNumOrientations(4);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(det.runsOnBin(1, k)) << k;
}

TEST(Vote3DeepDetector, NmsKeepsOneBoxPerObjectAndSeparatesNeighbours) {
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.addModel(templateModel("Car", 4.0f, 1.6f, 1.4f, 8, 300.0f));
  const OrientedBox a = carAt(10.0f, 3.0f, 0.0f), b = carAt(10.0f, 6.0f, 0.0f),
                    c = carAt(25.0f, -8.0f, 1.2f);
  const auto dets = run(det, objectCloud({a, b, c}));
  ASSERT_EQ(dets.size(), 3u);
  for (const OrientedBox& t : {a, b, c}) {
    int matched = 0;
    for (const Detection& d : dets) matched += overlap3d(d.box, t) > 0.4;
    EXPECT_EQ(matched, 1);
  }
  EXPECT_GT(det.getLastTiming().candidates, 3u);
}

TEST(Vote3DeepDetector, SameResultForAnyThreadCount) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  loadPointCloud(kSample + "/velodyne/000001.bin", *cloud);
  for (const OrientedBox& b : {carAt(8, 2, 0.4f), carAt(14, -3, 1.9f)}) addSolidBox(*cloud, b);
  std::vector<std::vector<Detection>> results;
  for (int t : {1, 2, 3, -2}) {  // -2: two threads inside the engine
    Vote3DeepDetector<pcl::PointXYZI> det;
    det.addModel(templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 200.0f));
    det.addModel(templateModel("Pedestrian", 0.6f, 0.6f, 1.6f, 4, 30.0f));
    det.setNumThreads(std::abs(t));
    if (t < 0) det.setParallelism(Vote3DeepDetector<pcl::PointXYZI>::Parallelism::kEngine);
    det.setHeadingRefinement({"Car"});  // the refinements are per box: thread-independent too
    det.setCentreRefinement({"Pedestrian"});
    results.push_back(run(det, cloud));
  }
  ASSERT_FALSE(results[0].empty());
  for (std::size_t r = 1; r < results.size(); ++r) {
    ASSERT_EQ(results[r].size(), results[0].size());
    for (std::size_t i = 0; i < results[0].size(); ++i) {
      EXPECT_EQ(results[r][i].class_name, results[0][i].class_name);
      EXPECT_EQ(results[r][i].score, results[0][i].score);
      EXPECT_EQ(results[r][i].box.bottom_center, results[0][i].box.bottom_center);
      EXPECT_EQ(results[r][i].orientation_bin, results[0][i].orientation_bin);
    }
  }
}

TEST(Vote3DeepDetector, IndicesRestrictTheInputAndFindTheObjectsPoints) {
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.addModel(templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 500.0f));
  const OrientedBox front = carAt(15.0f, 1.0f, 0.0f), behind = carAt(-15.0f, 0.0f, 0.0f);
  const auto cloud = objectCloud({front, behind});
  EXPECT_EQ(run(det, cloud).size(), 2u);
  // The points ahead only (as an upstream view filter would pass them on).
  auto ahead = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if ((*cloud)[i].x > 0) ahead->push_back(static_cast<pcl::index_t>(i));
  det.setInputCloud(cloud);
  det.setIndices(ahead);
  std::vector<Detection> dets;
  det.detect(dets);
  ASSERT_EQ(dets.size(), 1u);
  const Detection& d = dets[0];
  EXPECT_GT(overlap3d(d.box, front), 0.5);
  EXPECT_EQ(det.getLastTiming().input_points, ahead->size());
  // The points of the detection are the object's.
  const pcl::Indices inside = pointsInDetection<pcl::PointXYZI>(cloud, d);
  std::size_t in_front = 0;
  for (const auto& p : cloud->points) in_front += front.contains(p.getVector3fMap());
  EXPECT_GE(inside.size(), in_front * 9 / 10);
  for (const auto i : inside) EXPECT_TRUE(front.contains((*cloud)[i].getVector3fMap(), 0.5f));
}

TEST(Vote3DeepDetector, ConfigureFromModelsAppliesEveryModelDefault) {
  Model car = templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 300.0f);
  car.metadata.nms_overlap = 0.3f;
  Model ped = templateModel("Pedestrian", 0.6f, 0.6f, 1.6f, 2, 5.0f);
  ped.metadata.nms_overlap = 0.05f;
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.setModels({car, ped});
  EXPECT_FLOAT_EQ(det.getScoreThreshold("Car"), 300.0f);
  EXPECT_FLOAT_EQ(det.getScoreThreshold("Pedestrian"), 5.0f);
  EXPECT_NEAR(det.getNmsOverlap("Car"), 0.3, 1e-7);
  EXPECT_NEAR(det.getNmsOverlap("Pedestrian"), 0.05, 1e-7);
  EXPECT_EQ(det.getNumOrientations(), 0);
  EXPECT_EQ(det.orientationBins().count(), 4);
  EXPECT_EQ(det.getOrientationSpan(), kPi);  // exactly pi, though the file holds a float
  // Overrides, then back to the models' values.
  det.setScoreThreshold("Car", 1.0f);
  det.setNmsOverlap(0.5);
  det.setNumOrientations(8);
  det.setOrientationSpan(kTwoPi);
  EXPECT_FLOAT_EQ(det.getScoreThreshold("Car"), 1.0f);
  EXPECT_EQ(det.getNmsOverlap("Pedestrian"), 0.5);
  det.configureFromModels();
  EXPECT_FLOAT_EQ(det.getScoreThreshold("Car"), 300.0f);
  EXPECT_NEAR(det.getNmsOverlap("Pedestrian"), 0.05, 1e-7);
  EXPECT_EQ(det.getNumOrientations(), 0);
  EXPECT_EQ(det.getOrientationSpan(), kPi);
  // A model trained over 2 pi runs over 2 pi: its bins keep the direction.
  Model full = templateModel("Car", 4.0f, 1.6f, 1.4f, 8, 300.0f);
  full.metadata.orientation_span = static_cast<float>(kTwoPi);
  Vote3DeepDetector<pcl::PointXYZI> det2;
  det2.addModel(full);
  EXPECT_EQ(det2.getOrientationSpan(), kTwoPi);
  EXPECT_DOUBLE_EQ(det2.orientationBins().heading(4), kPi);
  // Models that cannot share the bins are refused, and the detector keeps its models.
  EXPECT_THROW(det2.addModel(ped), std::invalid_argument);
  EXPECT_THROW(det.setModels({car, full}), std::invalid_argument);
  EXPECT_EQ(det.getModels().size(), 2u);
  EXPECT_EQ(det.getOrientationSpan(), kPi);
}

TEST(Vote3DeepDetector, PerClassNmsOverlap) {
  // Two cars side by side overlap a little on the ground: a loose car NMS keeps both, a strict
  // one only the better; the pedestrian model's own value does not change the cars'.
  const OrientedBox a = carAt(10.0f, 3.0f, 0.0f), b = carAt(10.0f, 4.5f, 0.0f);
  Model car = templateModel("Car", 4.0f, 1.6f, 1.4f, 1, 300.0f);
  Model ped = templateModel("Pedestrian", 0.6f, 0.6f, 1.6f, 1, 1e6f);
  auto count = [&](float car_overlap, float ped_overlap) {
    car.metadata.nms_overlap = car_overlap;
    ped.metadata.nms_overlap = ped_overlap;
    Vote3DeepDetector<pcl::PointXYZI> det;
    det.setModels({car, ped});
    return run(det, objectCloud({a, b})).size();
  };
  const std::size_t strict = count(0.0f, 0.9f), loose = count(0.9f, 0.0f);
  EXPECT_GE(strict, 1u);
  EXPECT_GT(loose, strict);
}

TEST(Vote3DeepDetector, HostileCloudsGiveDefinedResults) {
  Vote3DeepDetector<pcl::PointXYZI> det;
  // A cheap model (3x3x3 linear) so that the 2-million-point cloud runs quickly.
  ModelDescription d;
  d.name = "tiny";
  d.layers.push_back(LayerDescription{KernelSize{3, 3, 3}, 1, false});
  Model m;
  m.network = std::make_shared<Network>(d);
  m.network->initializeHe(3);
  m.metadata.class_name = "Pedestrian";
  m.metadata.box = ObjectBox{0.8f, 0.8f, 1.8f};
  m.metadata.orientation_bins = 2;
  m.metadata.score_threshold = 5.0f;
  det.addModel(m);
  // The refinements after NMS see the same hostile points.
  det.setHeadingRefinement({"Pedestrian"});
  det.setCentreRefinement({"Pedestrian"});
  std::vector<Detection> out;
  // No cloud set.
  EXPECT_THROW(det.detect(out), std::runtime_error);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  EXPECT_TRUE(run(det, cloud).empty());  // empty
  for (int i = 0; i < 3; ++i) {
    pcl::PointXYZI p;
    p.x = 5.0f + i, p.y = 0, p.z = 0, p.intensity = 0.3f;
    cloud->push_back(p);
  }
  EXPECT_NO_THROW(run(det, cloud));  // 3 points
  cloud->clear();
  for (int i = 0; i < 1000; ++i) {
    pcl::PointXYZI p;
    p.x = 1e6f + i, p.y = -1e7f, p.z = 500.0f, p.intensity = 1.0f;
    cloud->push_back(p);
  }
  EXPECT_TRUE(run(det, cloud).empty());  // all outside the crop volume
  EXPECT_EQ(det.getLastTiming().input_points, 0u);
  cloud->clear();
  const float bad[] = {NAN, INFINITY, -INFINITY};
  for (float v : bad)
    for (int axis = 0; axis < 3; ++axis) {
      pcl::PointXYZI p;
      p.x = 5, p.y = 1, p.z = 0, p.intensity = 0.2f;
      (&p.x)[axis] = v;
      cloud->push_back(p);
    }
  cloud->is_dense = false;
  EXPECT_TRUE(run(det, cloud).empty());  // NaN / inf coordinates are skipped
  // Two million random points.
  std::mt19937 rng(5);
  // z inside the default crop volume, so every point reaches the detector.
  std::uniform_real_distribution<float> ux(-70.0f, 70.0f), uz(-2.0f, 1.0f), ui(0.0f, 1.0f);
  cloud->clear();
  cloud->resize(2000000);
  for (auto& p : cloud->points) p.x = ux(rng), p.y = ux(rng), p.z = uz(rng), p.intensity = ui(rng);
  cloud->width = static_cast<std::uint32_t>(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;
  det.setMaxDetectionsPerClass(100);
  const auto many = run(det, cloud);
  EXPECT_LE(many.size(), 100u);
  for (const Detection& d : many) {
    EXPECT_TRUE(d.box.bottom_center.allFinite());
    EXPECT_TRUE(std::isfinite(d.box.yaw));
  }
  EXPECT_EQ(det.getLastTiming().input_points, 2000000u);
}

TEST(Vote3DeepDetector, RejectsModelsItCannotRun) {
  Vote3DeepDetector<pcl::PointXYZ> det;
  Model none;
  EXPECT_THROW(det.addModel(none), std::invalid_argument);
  Model nobox = templateModel("Car", 4, 1.6f, 1.4f, 4, 1);
  nobox.metadata.box = ObjectBox{};
  EXPECT_THROW(det.addModel(nobox), std::invalid_argument);
  det.addModel(templateModel("Car", 4, 1.6f, 1.4f, 4, 1));
  EXPECT_THROW(det.addModel(templateModel("Car", 4, 1.6f, 1.4f, 4, 1)), std::invalid_argument);
  EXPECT_THROW(det.setNumOrientations(-1), std::invalid_argument);
  EXPECT_THROW(det.setNmsOverlap(1.5), std::invalid_argument);
  std::vector<Detection> out;
  EXPECT_THROW(det.detect(out), std::runtime_error);  // no input cloud
}

TEST(ModelMetadata, VersionOneFilesWithoutTheNewKeysStillLoad) {
  const Model m = templateModel("Cyclist", 1.7f, 0.6f, 1.7f, 6, 0.5f);
  std::vector<std::uint8_t> bytes = serializeModel(*m.network, m.metadata);
  // Rebuild the file with a header that lacks the keys added after version 1.
  const std::uint32_t h = bytes[12] | (bytes[13] << 8) | (bytes[14] << 16) | (bytes[15] << 24);
  nlohmann::json header =
      nlohmann::json::parse(std::string(bytes.begin() + 16, bytes.begin() + 16 + h));
  for (const char* k : {"orientation_span", "nms_overlap", "features"}) {
    ASSERT_TRUE(header["metadata"].contains(k));
    header["metadata"].erase(k);
  }
  const std::string nh = header.dump();
  std::vector<std::uint8_t> out(bytes.begin(), bytes.begin() + 12);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(nh.size() >> (8 * i)));
  out.insert(out.end(), nh.begin(), nh.end());
  out.insert(out.end(), bytes.begin() + 16 + h, bytes.end() - 4);
  const std::uint32_t crc = crc32(out.data(), out.size());
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  const Model back = parseModel(out, "v1.v3dmodel");
  EXPECT_EQ(back.metadata.class_name, "Cyclist");
  EXPECT_NEAR(back.metadata.orientation_span, kPi, 1e-6);
  EXPECT_FLOAT_EQ(back.metadata.nms_overlap, 0.1f);
  EXPECT_EQ(back.metadata.features, std::string(kVoxelFeatureDefinition));
  // A metadata default that cannot be saved is caught with a clear message.
  ModelMetadata zero = m.metadata;
  zero.box = ObjectBox{};
  try {
    serializeModel(*m.network, zero);
    FAIL() << "a 0 x 0 x 0 box was saved";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("box"), std::string::npos);
  }
}

TEST(Vote3DeepDetector, ScoreSearchComesFromTheModelAndKeepsTheDetections) {
  // The bundled car on a real frame: the coarse-to-fine search returns the exact search's
  // detections (with a margin above every score, it can only miss cells no lattice column near
  // them holds; none of a detection's); the model file's setting is the class's default.
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  loadPointCloud(kSample + "/velodyne/000000.bin", *cloud);
  Model car = loadModel(std::string(VOTE3DEEP_DATA_DIR) + "/models/car.v3dmodel");
  car.metadata.score_search.reset();
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.setModels({car});
  det.setScoreThreshold("Car", -1.0f);
  EXPECT_EQ(det.getScoreSearch("Car").stride, 1);
  const std::vector<Detection> exact = run(det, cloud);
  ASSERT_FALSE(exact.empty());
  car.metadata.score_search = ScoreSearch{2, 1e6f, 2};
  det.setModels({car});
  det.setScoreThreshold("Car", -1.0f);
  EXPECT_EQ(det.getScoreSearch("Car").stride, 2);
  EXPECT_EQ(det.getScoreSearch("Pedestrian").stride, 1);  // no model: exact
  const std::vector<Detection> coarse = run(det, cloud);
  ASSERT_EQ(coarse.size(), exact.size());
  for (std::size_t i = 0; i < exact.size(); ++i) {
    EXPECT_EQ(coarse[i].score, exact[i].score);
    EXPECT_EQ(coarse[i].box.bottom_center, exact[i].box.bottom_center);
  }
  EXPECT_THROW(det.setScoreSearch("Car", ScoreSearch{0, 1.0f}), std::invalid_argument);
  EXPECT_THROW(det.setScoreSearch("Car", ScoreSearch{2, -0.5f}), std::invalid_argument);
  EXPECT_THROW(det.setScoreSearch("Car", ScoreSearch{2, 1.0f, 65}), std::invalid_argument);
}

TEST(Vote3DeepDetector, SharedFirstLayerKeepsEveryDetectionAndStatistic) {
  // The three bundled models on a real 360-degree frame at threshold -1 (many detections):
  // their first layers run shared (the default) or each alone give the same detections,
  // bitwise, and the same per-layer statistics; the car and pedestrian share bin 1, all three
  // bin 0.
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  loadPointCloud(kSample + "/velodyne/000000.bin", *cloud);
  std::vector<Model> models;
  for (const char* name : {"car", "pedestrian", "cyclist"})
    models.push_back(loadModel(std::string(VOTE3DEEP_DATA_DIR) + "/models/" + name + ".v3dmodel"));
  for (const int threads : {1, 2}) {
    Vote3DeepDetector<pcl::PointXYZI> det;
    det.setModels(models);
    det.setNumThreads(threads);
    for (const char* c : {"Car", "Pedestrian", "Cyclist"}) det.setScoreThreshold(c, -1.0f);
    EXPECT_TRUE(det.getShareFirstLayer());
    const std::vector<Detection> shared = run(det, cloud);
    const DetectionTiming with = det.getLastTiming();
    det.setShareFirstLayer(false);
    const std::vector<Detection> alone = run(det, cloud);
    const DetectionTiming without = det.getLastTiming();
    EXPECT_GT(with.shared_first_layer_ms, 0.0);
    EXPECT_EQ(without.shared_first_layer_ms, 0.0);
    ASSERT_GT(alone.size(), 20u);
    ASSERT_EQ(shared.size(), alone.size());
    for (std::size_t i = 0; i < alone.size(); ++i) {
      EXPECT_EQ(shared[i].class_name, alone[i].class_name);
      EXPECT_EQ(shared[i].score, alone[i].score);
      EXPECT_EQ(shared[i].box.bottom_center, alone[i].box.bottom_center);
      EXPECT_EQ(shared[i].box.yaw, alone[i].box.yaw);
    }
    for (const auto& [cls, layers] : without.layer_stats) {
      const std::vector<LayerStats>& s = with.layer_stats.at(cls);
      ASSERT_EQ(s.size(), layers.size()) << cls;
      for (std::size_t l = 0; l < layers.size(); ++l) {
        EXPECT_EQ(s[l].cells_in, layers[l].cells_in) << cls << " layer " << l;
        EXPECT_EQ(s[l].cells_voted, layers[l].cells_voted) << cls << " layer " << l;
        EXPECT_EQ(s[l].cells_out, layers[l].cells_out) << cls << " layer " << l;
        EXPECT_DOUBLE_EQ(s[l].fraction_nonzero, layers[l].fraction_nonzero) << cls;
      }
    }
  }
}
