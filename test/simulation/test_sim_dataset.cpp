// Scenes and frames reproducible from (seed, frame); the written KITTI tree loads with the
// project's readers; resume skips finished frames; configs are validated with clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/dirs_test_support.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/simulation/dataset_runner.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/scene_generator.h"
#include "pcl_vote3deep/simulation/simulator_revision.h"

using namespace pcl_vote3deep;
namespace fs = std::filesystem;

namespace {
fs::path tempDir(const std::string& name) { return pcl_vote3deep::test::freshTestDir(name); }

bool sameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  if (a.vertices.size() != b.vertices.size() || a.triangles.size() != b.triangles.size())
    return false;
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
    if (a.vertices[i] != b.vertices[i]) return false;
  return a.triangles == b.triangles && a.materials == b.materials;
}
}  // namespace

TEST(SceneGenerator, DeterministicFromSeedAndFrame) {
  const SceneGenerator gen;
  const Scene a = gen.generate(7, 3), b = gen.generate(7, 3), c = gen.generate(7, 4),
              d = gen.generate(8, 3);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_TRUE(sameMesh(a.objects[i].mesh, b.objects[i].mesh));
    EXPECT_EQ(a.objects[i].position, b.objects[i].position);
    EXPECT_EQ(a.objects[i].yaw, b.objects[i].yaw);
  }
  auto differs = [](const Scene& x, const Scene& y) {
    if (x.objects.size() != y.objects.size()) return true;
    for (std::size_t i = 0; i < x.objects.size(); ++i)
      if (x.objects[i].position != y.objects[i].position) return true;
    return false;
  };
  EXPECT_TRUE(differs(a, c));
  EXPECT_TRUE(differs(a, d));
}

TEST(SceneGenerator, ScenesHaveStreetsClutterAndNonOverlappingRoadUsers) {
  const SceneGenerator gen;
  int layouts[3] = {0, 0, 0};
  for (int f = 0; f < 12; ++f) {
    const Scene s = gen.generate(1, f);
    ++layouts[static_cast<int>(s.layout)];
    const auto labelled = s.labelledObjects();
    EXPECT_GE(static_cast<int>(labelled.size()), 5);
    // Road users plus the parked cars lining up to two parking lanes of 2 x extent metres.
    const SceneParameters p;
    EXPECT_LE(static_cast<int>(labelled.size()),
              p.max_objects + static_cast<int>(4 * p.extent / 3.8f));
    EXPECT_GT(s.objects.size() - labelled.size(), 30u);  // buildings, trees, poles, ...
    for (std::size_t i = 0; i < labelled.size(); ++i) {
      const OrientedBox bi = s.objects[labelled[i]].labelBox();
      // Standing on the road (ground_z) or on a sidewalk (curb 0.10-0.16 m).
      EXPECT_GE(bi.bottom_center.z(), s.ground_z - 0.001f);
      EXPECT_LE(bi.bottom_center.z(), s.ground_z + 0.17f);
      for (std::size_t j = i + 1; j < labelled.size(); ++j) {
        const OrientedBox bj = s.objects[labelled[j]].labelBox();
        EXPECT_FALSE(bi.contains(bj.bottom_center + Eigen::Vector3f(0, 0, 0.1f)));
      }
    }
  }
  EXPECT_GT(layouts[0] + layouts[1] + layouts[2], 0);
  // Sensor height and tilt vary from scene to scene, within 2 sigma.
  const Scene s0 = gen.generate(1, 0), s1 = gen.generate(1, 1);
  EXPECT_NE(s0.ground_z, s1.ground_z);
  EXPECT_NEAR(s0.ground_z, -1.73f, 0.061f);
  EXPECT_LE(std::abs(s0.sensor_pitch), 2 * 0.5f * 3.1416f / 180.0f + 1e-6f);
  EXPECT_GT((layouts[0] > 0) + (layouts[1] > 0) + (layouts[2] > 0), 1);
}

// Crossings carry signal posts at their corners (3-4.5 m tall, a pole's footprint): more of
// them than the other layouts, whose sidewalks get one now and then.
TEST(SceneGenerator, CrossingsHaveTrafficLights) {
  const SceneGenerator gen;
  int crossing = 0, other = 0, posts_crossing = 0, posts_other = 0;
  for (int f = 0; f < 24; ++f) {
    const Scene s = gen.generate(3, f);
    int posts = 0;
    for (const SceneObject& o : s.objects) {
      if (o.isLabelled()) continue;
      const OrientedBox b = o.labelBox();
      // Traffic-light posts and the shortest street lights share this size range.
      posts += b.height >= 3.0f && b.height <= 4.65f && std::max(b.length, b.width) <= 0.9f &&
               b.bottom_center.head<2>().norm() < 80.0f;
    }
    if (s.layout == RoadLayout::Crossing)
      ++crossing, posts_crossing += posts;
    else
      ++other, posts_other += posts;
  }
  ASSERT_GT(crossing, 0);
  ASSERT_GT(other, 0);
  EXPECT_GT(static_cast<double>(posts_crossing) / crossing,
            static_cast<double>(posts_other) / other + 2.0);
}

// The default scenes of seed 1 (frames 0-3), reduced to integers that do not depend on the CPU
// (no ray casting: object and triangle counts, positions rounded to 10 cm), pinned to
// kSimulatorRevision: a change of the scenes fails here until the revision is bumped (so that
// vote3deep_simulate stops resuming folders of the old scenes) and the numbers are updated.
TEST(SimulatorRevision, FingerprintOfTheDefaultScenes) {
  const SceneGenerator gen;
  long objects = 0, triangles = 0, labelled = 0, position = 0;
  for (int f = 0; f < 4; ++f) {
    const Scene s = gen.generate(1, f);
    objects += static_cast<long>(s.objects.size());
    labelled += static_cast<long>(s.labelledObjects().size());
    for (const SceneObject& o : s.objects) {
      triangles += static_cast<long>(o.mesh.triangles.size());
      position += std::lround(10.0f * (std::abs(o.position.x()) + std::abs(o.position.y())));
    }
  }
  std::printf("revision %d: objects %ld, labelled %ld, triangles %ld, position %ld\n",
              kSimulatorRevision, objects, labelled, triangles, position);
  // Revisions 5 and 6 changed the labels only (label_annotation.h, the labelling thresholds):
  // the scenes are revision 4's.
  ASSERT_EQ(kSimulatorRevision, 6) << "update the fingerprint below with the revision";
  EXPECT_EQ(objects, 1621);
  EXPECT_EQ(labelled, 145);
  EXPECT_EQ(triangles, 491848);
  EXPECT_EQ(position, 1329509);
}

TEST(FrameSimulator, FramesAreReproducibleAndKittiLike) {
  const FrameSimulator sim(SimulationConfig(), defaultKittiCalibration());
  Scene scene;
  SimulatedScan scan;
  const SimulatedFrame a = sim.simulate(11, 2, scene, scan);
  const SimulatedFrame b = sim.simulate(11, 2);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); i += 97) {
    EXPECT_EQ(a.cloud[i].x, b.cloud[i].x);
    EXPECT_EQ(a.cloud[i].intensity, b.cloud[i].intensity);
  }
  ASSERT_EQ(a.labels.size(), b.labels.size());
  for (std::size_t i = 0; i < a.labels.size(); ++i)
    EXPECT_EQ(formatKittiLabelLine(a.labels[i]), formatKittiLabelLine(b.labels[i]));
  // A real KITTI frame has ~115-127k points (data/kitti_sample).
  EXPECT_GT(a.cloud.size(), 70000u);
  EXPECT_LT(a.cloud.size(), 170000u);
  EXPECT_EQ(scan.point_object.size(), a.cloud.size());
  for (const auto& p : a.cloud) {
    ASSERT_LE(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 120.5f);
    ASSERT_GE(p.intensity, 0.0f);
    ASSERT_LE(p.intensity, 1.0f);
    ASSERT_LT(p.z, 30.0f);
  }
}

TEST(KittiDatasetWriter, TreeLoadsWithProjectReadersAndResumes) {
  const fs::path dir = tempDir("sim_tree");
  SimulationConfig config;
  config.scene.extent = 40.0f;
  const FrameSimulator sim(config, defaultKittiCalibration());
  const KittiDatasetWriter writer(dir.string(), sim.calibration());
  DatasetRunOptions opt;
  opt.num_frames = 3;
  opt.threads = 2;
  int calls = 0;
  std::vector<int> progress_seen;
  const DatasetRunner runner(writer, opt);
  auto producer = [&](int f) {
#pragma omp atomic
    ++calls;
    return sim.simulate(5, f);
  };
  DatasetProgress p =
      runner.run(producer, [&](const DatasetProgress& q) { progress_seen.push_back(q.finished); });
  EXPECT_EQ(p.written, 3);
  EXPECT_EQ(p.skipped, 0);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(progress_seen.size(), 3u);

  const FrameSource src(dir.string());
  EXPECT_TRUE(src.isKittiLayout());
  ASSERT_EQ(src.ids().size(), 3u);
  EXPECT_EQ(src.ids()[0], "000000");
  const auto train = src.splitIds("train"), val = src.splitIds("val");
  EXPECT_EQ(train.size() + val.size(), 3u);
  EXPECT_EQ(train.size(), 2u);  // round(0.8 * 3)
  for (const auto& id : src.ids()) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    const CloudLoadStats st = loadPointCloud(src.cloudPath(id), cloud);
    EXPECT_GT(st.points_read, 10000u);
    EXPECT_EQ(st.points_dropped, 0u);
    const auto labels = readKittiLabels(src.labelPath(id));
    const auto labels2 = src.loadLabels(id);
    ASSERT_TRUE(labels2.has_value());
    EXPECT_EQ(labels.size(), labels2->size());
    const KittiCalibration k = KittiCalibration::load(src.calibPath(id));
    EXPECT_NEAR(k.P[2](0, 3), defaultKittiCalibration().P[2](0, 3), 1e-6);
    EXPECT_TRUE(src.loadCalibration(id).has_value());
  }
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();

  // Resume: delete one frame's label; a second run regenerates only that frame, identically.
  const std::string label1 = writer.labelPath(1);
  std::ifstream in(label1);
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  fs::remove(label1);
  EXPECT_FALSE(writer.isFrameComplete(1));
  std::ofstream(writer.labelPath(2) + ".tmp.123.4.partial") << "partial";  // a killed run's
  std::ofstream(writer.velodynePath(2) + ".tmp.123.5.partial") << "partial";
  EXPECT_EQ(FrameSource(dir.string()).ids().size(), 3u);  // temporaries are never frames
  calls = 0;
  opt.num_frames = 4;  // and extend the set by one frame
  p = DatasetRunner(writer, opt).run(producer);
  EXPECT_EQ(p.skipped, 2);
  EXPECT_EQ(p.written, 2);
  EXPECT_EQ(calls, 2);
  std::ifstream in2(label1);
  const std::string after((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_EQ(before, after);
  EXPECT_EQ(FrameSource(dir.string()).ids().size(), 4u);
  EXPECT_FALSE(fs::exists(writer.labelPath(2) + ".tmp.123.4.partial"));
  EXPECT_FALSE(fs::exists(writer.velodynePath(2) + ".tmp.123.5.partial"));

  // The thread count changes nothing: a 1-thread run writes byte-identical files.
  const fs::path dir1 = tempDir("sim_tree_1thread");
  const KittiDatasetWriter writer1(dir1.string(), sim.calibration());
  opt.threads = 1;
  DatasetRunner(writer1, opt).run(producer);
  auto bytes = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  for (int f = 0; f < 4; ++f) {
    EXPECT_EQ(bytes(writer.velodynePath(f)), bytes(writer1.velodynePath(f))) << f;
    EXPECT_EQ(bytes(writer.labelPath(f)), bytes(writer1.labelPath(f))) << f;
    EXPECT_EQ(bytes(writer.calibPath(f)), bytes(writer1.calibPath(f))) << f;
  }
}

TEST(SimulationConfig, JsonRoundTripAndClearErrors) {
  SimulationConfig c;
  c.scene.min_objects = 3;
  c.scene.class_mix.cyclist = 0.5f;
  c.sensor.range_noise_sigma = 0.03f;
  const SimulationConfig back = parseSimulationConfig(simulationConfigToJson(c));
  EXPECT_EQ(back.scene.min_objects, 3);
  EXPECT_FLOAT_EQ(back.scene.class_mix.cyclist, 0.5f);
  EXPECT_FLOAT_EQ(back.sensor.range_noise_sigma, 0.03f);
  // A partial file keeps the defaults.
  const SimulationConfig partial = parseSimulationConfig(R"({"scene": {"max_objects": 30}})");
  EXPECT_EQ(partial.scene.max_objects, 30);
  EXPECT_EQ(partial.scene.min_objects, SceneParameters().min_objects);

  auto message = [](const std::string& text) {
    try {
      parseSimulationConfig(text, "my.json");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"scene": {"max_objets": 3}})").find("unknown key 'scene.max_objets'"),
            std::string::npos);
  EXPECT_NE(
      message(R"({"sensor": {"max_range": "far"}})").find("'sensor.max_range' must be a number"),
      std::string::npos);
  EXPECT_NE(message(R"({"scene": {"min_objects": 5, "max_objects": 2}})").find("scene.min_objects"),
            std::string::npos);
  EXPECT_NE(message("{ not json").find("invalid JSON"), std::string::npos);
  EXPECT_EQ(message("{ not json").rfind("my.json", 0), 0u);
  EXPECT_THROW(loadSimulationConfig("/nonexistent/config.json"), IoError);
}
