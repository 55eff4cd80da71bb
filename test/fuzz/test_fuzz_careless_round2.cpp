// Careless input at the library level, round two (issue 37; issue 36 item 1): indices outside the
// cloud (a SIGSEGV before: index 115,384 of a 115,384-point cloud read out of bounds), the
// intensity rule that makes a 0-255 cloud work on the first try and refuses an ambiguous 0-100
// one, class names the setters silently accepted, one detector used from two threads, clouds
// in another frame or at another height, constant intensities, .bin files of another layout.
// Each case gave a crash or a silently wrong answer before the fix.
#include <gtest/gtest.h>
#include <pcl/exceptions.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/detection_test_support.h"
#include "common/dirs_test_support.h"
#include "common/error_text_test_support.h"
#include "pcl_vote3deep/common/number_text.h"
#include "pcl_vote3deep/detection/input_check.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/io/scalar_field.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

const std::string kFrame = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample/velodyne/000000.bin";

fs::path scratch() {
  return test::freshTestDir(std::string("careless_round2_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

using pcl_vote3deep::test::errorOf;
using pcl_vote3deep::test::has;

pcl::PointCloud<pcl::PointXYZI>::Ptr kittiFrame() {
  auto c = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  loadPointCloud(kFrame, *c);
  return c;
}

/// A car-sized block of points with intensities spread over [0, scale].
pcl::PointCloud<pcl::PointXYZI>::Ptr blockCloud(float scale) {
  auto c = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  test::addSolidBox(*c, test::carAt(10.0f, 0.0f, 0.0f));
  for (std::size_t i = 0; i < c->size(); ++i)
    (*c)[i].intensity = scale * static_cast<float>(i % 100) / 99.0f;
  return c;
}

/// The template car model with a weight on the mean intensity, so the scale changes scores.
Model intensityCarModel() {
  Model m = test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 10.0f);
  m.network->layer(0).weights()[kIntensityMean] = 1.0f;
  return m;
}

std::vector<Model> bundledModels() {
  std::vector<Model> models;
  for (const char* name : {"car", "pedestrian", "cyclist"})
    models.push_back(loadModel(bundledModelDirectory() + "/" + name + ".v3dmodel"));
  return models;
}

}  // namespace

// Row 1: setIndices with an index >= size (or negative) read out of bounds: SIGSEGV for
// 200000 or 50000000 on a 115,384-point frame, a silent read past the end for 115384.
TEST(CarelessRound2, IndicesOutsideTheCloudAreRefusedNamingIndexAndSize) {
  const auto cloud = kittiFrame();
  const std::size_t n = cloud->size();
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.setModels(bundledModels());
  det.setInputCloud(cloud);
  for (const int bad : {static_cast<int>(n), 200000, 50000000, -5}) {
    det.setIndices(std::make_shared<pcl::Indices>(pcl::Indices{0, 1, 2, bad}));
    std::vector<Detection> d;
    const std::string e = errorOf<pcl::PCLException>([&] { det.detect(d); });
    EXPECT_TRUE(has(e, "Vote3DeepDetector") && has(e, "index " + std::to_string(bad)) &&
                has(e, std::to_string(n) + " points"))
        << e;
    EXPECT_TRUE(d.empty());
  }
  // The detector is usable again afterwards (the guard and the state were released).
  det.setIndices(std::make_shared<pcl::Indices>(pcl::Indices{0, 1, 2}));
  std::vector<Detection> d;
  EXPECT_NO_THROW(det.detect(d));

  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(cloud);
  vfe.setIndices(std::make_shared<pcl::Indices>(pcl::Indices{5, static_cast<int>(n) + 3}));
  SparseFeatureGrid grid;
  const std::string e = errorOf<pcl::PCLException>([&] { vfe.computeFeatureGrid(grid); });
  EXPECT_TRUE(has(e, "VoxelFeatureEstimation") && has(e, "index " + std::to_string(n + 3)) &&
              has(e, std::to_string(n) + " points"))
      << e;
  pcl::PointCloud<pcl::PointXYZI> centroids;
  EXPECT_THROW(vfe.filter(centroids), pcl::PCLException);
  pcl::PointCloud<VoxelFeature> features;
  EXPECT_THROW(vfe.computeFeatureCloud(features), pcl::PCLException);
}

// The fuzz side of row 1: random index lists, some with an index outside the cloud, through the
// features filter and the detector: a throw exactly when one is outside, never a crash.
TEST(CarelessRound2, RandomIndicesFuzz) {
  auto cloud = blockCloud(1.0f);
  const int n = static_cast<int>(cloud->size());
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, intensityCarModel(), cloud);
  std::mt19937 rng(37);
  std::uniform_int_distribution<int> pick(0, n - 1), kind(0, 5), count(1, 200);
  int thrown = 0, ran = 0;
  for (int trial = 0; trial < 60; ++trial) {
    auto idx = std::make_shared<pcl::Indices>();
    const int m = count(rng);
    bool bad = false;
    for (int i = 0; i < m; ++i) {
      int v = pick(rng);
      if (kind(rng) == 0 && trial % 2 == 0) {
        const std::array<int, 5> wild = {n, n + 1, -1, -n, std::numeric_limits<int>::max()};
        v = wild[static_cast<std::size_t>(pick(rng)) % wild.size()];
        bad = true;
      }
      idx->push_back(v);
    }
    det.setIndices(idx);
    std::vector<Detection> d;
    VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setInputCloud(cloud);
    vfe.setIndices(idx);
    SparseFeatureGrid grid;
    if (bad) {
      EXPECT_THROW(det.detect(d), pcl::PCLException) << trial;
      EXPECT_THROW(vfe.computeFeatureGrid(grid), pcl::PCLException) << trial;
      ++thrown;
    } else {
      EXPECT_NO_THROW(det.detect(d)) << trial;
      EXPECT_NO_THROW(vfe.computeFeatureGrid(grid)) << trial;
      ++ran;
    }
  }
  EXPECT_GT(thrown, 5);
  EXPECT_GT(ran, 5);
}

// Issue 36 item 1 and row 3: the auto rule.
TEST(CarelessRound2, AutoIntensityRule) {
  using B = IntensityScaleBasis;
  const auto choose = [](std::vector<float> v, float type_scale = 0.0f) {
    return chooseIntensityScale(v, kAutoIntensityScale, type_scale);
  };
  // KITTI's [0, 1]: unchanged.
  EXPECT_EQ(choose({0.0f, 0.3f, 0.99f}).scale, 1.0f);
  // Float values proving 8 or 16 bits.
  const IntensityScaleChoice c255 = choose({0.0f, 40.0f, 212.5f});
  EXPECT_EQ(c255.scale, 255.0f);
  EXPECT_EQ(c255.basis, B::kValues);
  EXPECT_EQ(c255.largest, 212.5f);
  EXPECT_EQ(choose({0.0f, 100.5f}).scale, 255.0f);
  EXPECT_EQ(choose({0.0f, 300.0f, 40000.0f}).scale, 65535.0f);
  // The field's type proves the scale, whatever the values (a dim 0-255 scene).
  const IntensityScaleChoice typed = choose({0.0f, 3.0f, 40.0f}, 255.0f);
  EXPECT_EQ(typed.scale, 255.0f);
  EXPECT_EQ(typed.basis, B::kFieldType);
  EXPECT_EQ(choose({0.0f, 300.0f}, 65535.0f).scale, 65535.0f);
  EXPECT_EQ(typeFullScale(ScalarType::kUInt8), 255.0f);
  EXPECT_EQ(typeFullScale(ScalarType::kUInt16), 65535.0f);
  EXPECT_EQ(typeFullScale(ScalarType::kFloat32), 0.0f);
  EXPECT_EQ(typeFullScale(ScalarType::kInt16), 0.0f);
  // Ambiguous: a largest value in (1, 100] is refused naming the value and both scales.
  for (const float top : {1.5f, 37.0f, 100.0f}) {
    const std::string e = errorOf<std::runtime_error>([&] { choose({0.0f, 0.5f * top, top}); });
    EXPECT_TRUE(has(e, "largest value") && has(e, numberText(top)) &&
                has(e, "--intensity-scale 100") && has(e, "--intensity-scale 255"))
        << e;
  }
  // Negative or beyond 16 bits: refused, and no scale is suggested (following such a hint gave
  // garbage detections).
  for (const std::vector<float>& v :
       {std::vector<float>{-30.0f, -2.0f, 5.0f, 80.0f}, std::vector<float>{0.0f, 1e6f, 3e7f}}) {
    const std::string e = errorOf<std::runtime_error>([&] { choose(v); });
    EXPECT_TRUE(has(e, "no full scale") && has(e, "layout")) << e;
    for (const char* s : {"--intensity-scale 1 ", "--intensity-scale 255",
                          "--intensity-scale 65535", "--intensity-scale 100"})
      EXPECT_FALSE(has(e, s)) << e;
    // Also when a scale was given: the fix names none.
    const std::string g = errorOf<std::runtime_error>([&] { chooseIntensityScale(v, 1.0f); });
    EXPECT_TRUE(has(g, "no full scale")) << g;
    EXPECT_FALSE(has(g, "--intensity-scale 255")) << g;
  }
  // A given scale is strict: 1 refuses a 0-255 cloud (naming the fix) and an ambiguous one
  // (naming both).
  const std::string strict = errorOf<std::runtime_error>([&] {
    chooseIntensityScale({0.0f, 200.0f}, 1.0f);
  });
  EXPECT_TRUE(has(strict, "[0, 200]") && has(strict, "--intensity-scale 255") &&
              has(strict, "setIntensityScale(255)"))
      << strict;
  const std::string amb = errorOf<std::runtime_error>([&] {
    chooseIntensityScale({0.0f, 60.0f}, 1.0f);
  });
  EXPECT_TRUE(has(amb, "--intensity-scale 100") && has(amb, "--intensity-scale 255")) << amb;
  EXPECT_EQ(chooseIntensityScale({0.0f, 60.0f}, 100.0f).scale, 100.0f);
  // The note: said only when auto scaled, naming the scale and the options.
  const std::string note = intensityScaleNote(c255, 1.0f);
  EXPECT_TRUE(has(note, "[0, 255]") && has(note, "212.5") && has(note, "--intensity-scale 255") &&
              has(note, "--intensity-scale 1"))
      << note;
  EXPECT_TRUE(has(intensityScaleNote(typed, 1.0f), "unsigned 8-bit"));
  EXPECT_TRUE(intensityScaleNote(choose({0.0f, 0.5f}), 1.0f).empty());
  EXPECT_TRUE(intensityScaleNote(chooseIntensityScale({0.0f, 200.0f}, 255.0f), 1.0f).empty());
}

// Issue 36 item 1 through the library: the default detector scales a 0-255 cloud (the README
// snippet aborted on one) and says what it chose; setIntensityScale(1) keeps the refusal.
TEST(CarelessRound2, DefaultDetectorTakesA255CloudAndReportsTheScale) {
  Vote3DeepDetector<pcl::PointXYZI> det;
  EXPECT_EQ(det.getIntensityScale(), kAutoIntensityScale);
  std::vector<Detection> reference, d;
  test::useTemplateModel(det, intensityCarModel(), blockCloud(1.0f));
  det.detect(reference);
  ASSERT_FALSE(reference.empty());
  EXPECT_EQ(det.getLastIntensityScale().scale, 1.0f);
  det.setInputCloud(blockCloud(255.0f));
  det.detect(d);
  EXPECT_EQ(det.getLastIntensityScale().scale, 255.0f);
  EXPECT_EQ(det.getLastIntensityScale().basis, IntensityScaleBasis::kValues);
  ASSERT_EQ(d.size(), reference.size());
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_FLOAT_EQ(d[i].score, reference[i].score);
  // A uint8 field (the field scale set from the reader's stats): the type decides, even for a
  // dim cloud whose values alone are ambiguous.
  det.setInputCloud(blockCloud(60.0f));
  EXPECT_THROW(det.detect(d), std::runtime_error);
  det.setIntensityFieldScale(255.0f);
  EXPECT_NO_THROW(det.detect(d));
  EXPECT_EQ(det.getLastIntensityScale().basis, IntensityScaleBasis::kFieldType);
  EXPECT_THROW(det.setIntensityFieldScale(-1.0f), std::invalid_argument);
  det.setIntensityFieldScale(0.0f);
  det.setIntensityScale(1.0f);
  det.setInputCloud(blockCloud(255.0f));
  EXPECT_THROW(det.detect(d), std::runtime_error);
}

// The readers report the scale an intensity field's type proves.
TEST(CarelessRound2, ReadersReportTheIntensityTypesScale) {
  const fs::path dir = scratch();
  const auto write = [&](const std::string& name, const std::string& type, const std::string& size,
                         const std::string& value) {
    std::ofstream f(dir / name);
    f << "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 " << size << "\nTYPE F F F " << type
      << "\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 " << value << "\n4 5 6 "
      << value << "\n";
  };
  write("u8.pcd", "U", "1", "30");
  write("u16.pcd", "U", "2", "30");
  write("f.pcd", "F", "4", "30");
  pcl::PointCloud<pcl::PointXYZI> c;
  EXPECT_EQ(loadPointCloud((dir / "u8.pcd").string(), c).intensity_type_scale, 255.0f);
  EXPECT_EQ(loadPointCloud((dir / "u16.pcd").string(), c).intensity_type_scale, 65535.0f);
  EXPECT_EQ(loadPointCloud((dir / "f.pcd").string(), c).intensity_type_scale, 0.0f);
  EXPECT_EQ(loadPointCloud(kFrame, c).intensity_type_scale, 0.0f);
}

// Row 4: setBoxFit({"car"}) silently turned the car's box fit off; "Truck" or "car" in any
// class setter was accepted.
TEST(CarelessRound2, SettersRefuseClassesWithoutAModel) {
  Vote3DeepDetector<pcl::PointXYZI> det;
  EXPECT_THROW(det.setScoreThreshold("Car", 0.0f), std::invalid_argument);  // no model yet
  det.setModels(bundledModels());
  const std::vector<std::string> fit = det.getBoxFit();
  const std::string e = errorOf<std::invalid_argument>([&] { det.setBoxFit({"car"}); });
  EXPECT_TRUE(has(e, "setBoxFit") && has(e, "'car'") && has(e, "Car, Pedestrian, Cyclist")) << e;
  EXPECT_EQ(det.getBoxFit(), fit);  // unchanged
  EXPECT_THROW(det.setHeadingRefinement({"Truck"}), std::invalid_argument);
  EXPECT_THROW(det.setCentreRefinement({"Car", "pedestrian"}), std::invalid_argument);
  const float t = det.getScoreThreshold("Car");
  EXPECT_THROW(det.setScoreThreshold("car", 0.0f), std::invalid_argument);
  EXPECT_EQ(det.getScoreThreshold("Car"), t);
  EXPECT_NO_THROW(det.setBoxFit({"Car"}));
  EXPECT_NO_THROW(det.setBoxFit({}));
  EXPECT_NO_THROW(det.setScoreThreshold("Pedestrian", 0.5f));
}

// Row 7: one detector used from two threads, each setInputCloud + detect() on its own cloud,
// gave a result matching neither.  detect() now refuses to run twice at once (one detector per
// thread), and a run reads the cloud it started with.
TEST(CarelessRound2, ConcurrentDetectOnOneDetectorThrows) {
  const auto cloud = kittiFrame();
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.setModels(bundledModels());
  det.setNumThreads(1);
  det.setInputCloud(cloud);
  std::vector<Detection> reference;
  det.detect(reference);
  int refused = 0;
  for (int trial = 0; trial < 5 && refused == 0; ++trial) {
    std::atomic<int> ready{0};
    std::array<std::vector<Detection>, 2> out;
    std::array<std::string, 2> error;
    const auto work = [&](int t) {
      ++ready;
      while (ready.load() < 2) {
      }
      try {
        det.detect(out[static_cast<std::size_t>(t)]);
      } catch (const std::runtime_error& e) {
        error[static_cast<std::size_t>(t)] = e.what();
      }
    };
    std::thread a(work, 0), b(work, 1);
    a.join();
    b.join();
    for (int t = 0; t < 2; ++t) {
      const std::string& e = error[static_cast<std::size_t>(t)];
      if (e.empty()) {
        ASSERT_EQ(out[static_cast<std::size_t>(t)].size(), reference.size());
        for (std::size_t i = 0; i < reference.size(); ++i)
          EXPECT_EQ(out[static_cast<std::size_t>(t)][i].score, reference[i].score);
      } else {
        EXPECT_TRUE(has(e, "one detector per thread")) << e;
        ++refused;
      }
    }
    EXPECT_LE(refused, 1);  // never both
  }
  EXPECT_EQ(refused, 1) << "two detect() calls started together never overlapped";
  // A copy is a detector of its own: both run at once.
  Vote3DeepDetector<pcl::PointXYZI> copy = det;
  std::vector<Detection> a_out, b_out;
  std::thread a([&] { det.detect(a_out); }), b([&] { copy.detect(b_out); });
  a.join();
  b.join();
  EXPECT_EQ(a_out.size(), reference.size());
  EXPECT_EQ(b_out.size(), reference.size());
}

// Rows 6 and 12: a constant intensity, a camera-axis cloud (z forward, y down; 24 % of the points
// in the crop) or a sensor mounted 1 m higher gave other detections without a word.
TEST(CarelessRound2, InputChecksWarnAboutFrameHeightAndConstantIntensity) {
  using K = InputWarning::Kind;
  const auto cloud = kittiFrame();
  Vote3DeepDetector<pcl::PointXYZI> det;
  Eigen::Vector3f lo, hi;
  det.getCropBox(lo, hi);
  const auto kinds = [&](const pcl::PointCloud<pcl::PointXYZI>& c, const Eigen::Vector3f& l,
                         const Eigen::Vector3f& h) {
    std::vector<K> k;
    for (const InputWarning& w : inputWarnings(checkInput(c, nullptr, l, h))) k.push_back(w.kind);
    return k;
  };
  const InputCheck kitti = checkInput(*cloud, nullptr, lo, hi);
  ASSERT_TRUE(kitti.ground_z.has_value());
  EXPECT_NEAR(*kitti.ground_z, -1.73f, 0.1f);
  EXPECT_TRUE(inputWarnings(kitti).empty());

  pcl::PointCloud<pcl::PointXYZI> camera = *cloud, higher = *cloud, flat = *cloud;
  for (auto& p : camera) p = pcl::PointXYZI(-p.y, -p.z, p.x, p.intensity);  // x right, y down
  for (auto& p : higher) p.z -= 1.0f;
  for (auto& p : flat) p.intensity = 0.0f;
  const std::vector<InputWarning> cam = inputWarnings(checkInput(camera, nullptr, lo, hi));
  ASSERT_FALSE(cam.empty());
  EXPECT_EQ(cam.front().kind, K::kOutsideCrop);
  EXPECT_TRUE(has(cam.front().text, "--crop") && has(cam.front().text, "docs/input_conventions.md"))
      << cam.front().text;
  const std::vector<InputWarning> up = inputWarnings(checkInput(higher, nullptr, lo, hi));
  ASSERT_EQ(up.size(), 1u);
  EXPECT_EQ(up.front().kind, K::kGroundHeight);
  EXPECT_TRUE(has(up.front().text, "z = -2.") && has(up.front().text, "--crop=") &&
              has(up.front().text, "docs/input_conventions.md"))
      << up.front().text;
  // The crop it suggests for that mount makes the warning go.
  EXPECT_TRUE(kinds(higher, Eigen::Vector3f(-80, -80, -4), Eigen::Vector3f(80, 80, 0)).empty());
  EXPECT_EQ(kinds(flat, lo, hi), std::vector<K>{K::kConstantIntensity});
  // With indices: only those points count.
  pcl::Indices front;
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if ((*cloud)[i].x > 0) front.push_back(static_cast<int>(i));
  EXPECT_TRUE(inputWarnings(checkInput(*cloud, &front, lo, hi)).empty());
  pcl::Indices bad = {0, static_cast<int>(cloud->size())};
  EXPECT_THROW(checkInput(*cloud, &bad, lo, hi), std::invalid_argument);
}

// Row 2: a .bin of float64 values or of 5 float32 per point was read as 4 float32 per point,
// refused with the advice to pass --intensity-scale 255, and following it gave garbage.
TEST(CarelessRound2, VelodyneBinOfAnotherLayoutIsNamed) {
  const fs::path dir = scratch();
  const auto cloud = kittiFrame();
  std::vector<double> f64;
  std::vector<float> f5;
  for (const auto& p : *cloud) {
    f64.insert(f64.end(), {p.x, p.y, p.z, p.intensity});
    f5.insert(f5.end(), {p.x, p.y, p.z, p.intensity, 17.0f});
  }
  while (f5.size() % 4 != 0 || (f5.size() * 4) % 16 != 0) f5.resize(f5.size() - 5);
  const auto save = [&](const fs::path& p, const void* data, std::size_t bytes) {
    std::ofstream f(p, std::ios::binary);
    f.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  };
  save(dir / "f64.bin", f64.data(), f64.size() * sizeof(double));
  save(dir / "f5.bin", f5.data(), f5.size() * sizeof(float));
  pcl::PointCloud<pcl::PointXYZI> c;
  const std::string e64 = errorOf<IoError>([&] { loadPointCloud((dir / "f64.bin").string(), c); });
  EXPECT_TRUE(has(e64, "f64.bin") && has(e64, "4 float32 per point") && has(e64, "float64")) << e64;
  const std::string e5 = errorOf<IoError>([&] { loadPointCloud((dir / "f5.bin").string(), c); });
  EXPECT_TRUE(has(e5, "f5.bin") && has(e5, "5 float32 per point") &&
              has(e5, "negative reflectance"))
      << e5;
  for (const std::string& e : {e64, e5}) EXPECT_FALSE(has(e, "--intensity-scale")) << e;
  // The real layout still loads, and so does a millimetre cloud (warned about by the apps).
  EXPECT_NO_THROW(loadPointCloud(kFrame, c));
  for (auto& p : c) p.getVector3fMap() *= 1000.0f;
  saveVelodyneBin((dir / "mm.bin").string(), c);
  EXPECT_NO_THROW(loadPointCloud((dir / "mm.bin").string(), c));
}

// Row 10 (library part): a write that fails (a full disk) left its .partial file behind; 50 of
// them filled the disk.  /dev/full stands in for the full disk: the .partial is a link to it.
TEST(CarelessRound2, FailedAtomicWriteRemovesItsPartialFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const fs::path dir = scratch();
  const fs::path target = dir / "result.txt", partial = dir / "result.txt.partial";
  fs::create_symlink("/dev/full", partial);
  const std::string e =
      errorOf<IoError>([&] { writeWholeFileAtomic(target.string(), std::string(1 << 16, 'x')); });
  EXPECT_TRUE(has(e, "result.txt") && has(e, "No space left on device")) << e;
  EXPECT_FALSE(fs::exists(fs::symlink_status(partial)));
  EXPECT_FALSE(fs::exists(target));
}

// Issue 36 item 1, the README's library snippet (examples/detect_library/main.cpp) as written:
// on a 0-255 PCD it aborted with an uncaught exception; it now gives the .bin's detections.
TEST(CarelessRound2, ReadmeSnippetOnA255Pcd) {
  const fs::path dir = scratch();
  pcl::PointCloud<pcl::PointXYZI> c = *kittiFrame();
  for (auto& p : c) p.intensity *= 255.0f;
  savePointCloud((dir / "000000.pcd").string(), c);
  const auto snippet = [](const std::string& path) {
    pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
    pcl_vote3deep::loadPointCloud(path, *cloud);
    const std::string models = pcl_vote3deep::bundledModelDirectory();
    pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
    for (const char* name : {"car", "pedestrian", "cyclist"})
      detector.addModel(pcl_vote3deep::loadModel(models + "/" + name + ".v3dmodel"));
    detector.setInputCloud(cloud);
    std::vector<pcl_vote3deep::Detection> detections;
    detector.detect(detections);
    return detections;
  };
  const std::vector<Detection> ref = snippet(kFrame);
  std::vector<Detection> scaled;
  ASSERT_NO_THROW(scaled = snippet((dir / "000000.pcd").string()));
  ASSERT_FALSE(ref.empty());
  ASSERT_EQ(scaled.size(), ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_EQ(scaled[i].class_name, ref[i].class_name);
    EXPECT_EQ(scaled[i].score, ref[i].score);
    EXPECT_EQ(scaled[i].box.bottom_center, ref[i].box.bottom_center);
  }
}
