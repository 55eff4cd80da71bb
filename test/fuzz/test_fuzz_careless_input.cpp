// Foreign and careless input at the library level (issue 28): other sensors' intensity scales
// and field names, byte-order marks, duplicated split ids, inverted image boxes, result files
// without scores, symbolic-link loops and dangling links in a data folder, crafted and damaged
// model files, a zero crop volume, and the readers' point cap.  Each case gave a silently wrong
// answer (or a raw library message) before the fix.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/detection_test_support.h"
#include "common/dirs_test_support.h"
#include "common/error_text_test_support.h"
#include "common/files_test_support.h"
#include "common/io_test_support.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/evaluation/label_frames.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

using pcl_vote3deep::test::slurp;

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";
const std::string kBom = "\xEF\xBB\xBF";
const std::string kCarLine =
    "Car 0.00 0 -1.57 599.41 156.40 629.75 189.25 1.73 1.82 4.43 1.00 1.65 20.00 -1.59";

fs::path scratch() {
  return test::freshTestDir(std::string("careless_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

using pcl_vote3deep::test::errorOf;
using pcl_vote3deep::test::has;

/// A small cloud: a car-sized solid box 10 m ahead, intensities i in [0, 1] times `scale`.
pcl::PointCloud<pcl::PointXYZI>::Ptr boxCloud(float scale) {
  pcl::PointCloud<pcl::PointXYZI>::Ptr c(new pcl::PointCloud<pcl::PointXYZI>);
  OrientedBox b;
  b.bottom_center = Eigen::Vector3f(10.0f, 0.0f, -1.5f);
  b.length = 4.0f;
  b.width = 1.6f;
  b.height = 1.4f;
  test::addSolidBox(*c, b);
  for (std::size_t i = 0; i < c->size(); ++i)
    (*c)[i].intensity = scale * static_cast<float>(i % 100) / 99.0f;
  return c;
}

/// The model bytes with `edit` applied to the JSON header (and the checksum recomputed): a
/// crafted file that is internally consistent.
std::vector<std::uint8_t> craftedModel(const std::function<void(nlohmann::json&)>& edit,
                                       float first_weight = 0.0f) {
  const Model m = test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 10.0f);
  const std::vector<std::uint8_t> b = serializeModel(*m.network, m.metadata);
  std::uint32_t hlen;
  std::memcpy(&hlen, &b[12], 4);
  nlohmann::json h = nlohmann::json::parse(b.begin() + 16, b.begin() + 16 + hlen);
  edit(h);
  const std::string text = h.dump(1);
  std::vector<std::uint8_t> out(b.begin(), b.begin() + 12);
  const std::uint32_t n = static_cast<std::uint32_t>(text.size());
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), b.begin() + 16 + hlen, b.end() - 4);
  if (first_weight != 0.0f) std::memcpy(&out[16 + n + 8], &first_weight, 4);
  const std::uint32_t crc = crc32(out.data(), out.size());
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  return out;
}

}  // namespace

// Row 5: a UTF-8 byte-order mark before the first line (Windows editors) silently dropped the
// first object (its type read as "\xEF\xBB\xBFCar").
TEST(FuzzCarelessInput, ByteOrderMarkIsSkipped) {
  const fs::path dir = scratch();
  test::writeText((dir / "l.txt").string(), kBom + kCarLine + "\n" + kCarLine + " 0.9\n");
  const std::vector<KittiObject> objs = readKittiLabels((dir / "l.txt").string());
  ASSERT_EQ(objs.size(), 2u);
  EXPECT_EQ(objs[0].type, "Car");
  test::writeText((dir / "c.txt").string(), kBom + slurp(kSample + "/calib/000000.txt"));
  const KittiCalibration a = KittiCalibration::load((dir / "c.txt").string());
  const KittiCalibration b = KittiCalibration::load(kSample + "/calib/000000.txt");
  EXPECT_EQ(a.P[2], b.P[2]);
  EXPECT_EQ(a.Tr_velo_to_cam, b.Tr_velo_to_cam);
  test::writeText((dir / "ids.txt").string(), kBom + "000000\n000001\n");
  EXPECT_EQ(readIdList((dir / "ids.txt").string()), (std::vector<std::string>{"000000", "000001"}));
}

// Row 6: a split listing an id twice counted that frame twice.
TEST(FuzzCarelessInput, SplitListingAnIdTwiceIsRefused) {
  const fs::path dir = scratch();
  test::writeText((dir / "split.txt").string(), "000000\n000001\n000000\n");
  const std::string e = errorOf<IoError>([&] { readIdList((dir / "split.txt").string()); });
  EXPECT_TRUE(has(e, "split.txt:3") && has(e, "000000") && has(e, "twice")) << e;
  const FrameSource src(kSample);
  const std::string f = errorOf<IoError>([&] { src.splitIds((dir / "split.txt").string()); });
  EXPECT_TRUE(has(f, "split.txt:3") && has(f, "000000") && has(f, "twice")) << f;
}

// Row 7: a 2D box with right < left (or bottom < top) was accepted.
TEST(FuzzCarelessInput, InvertedImageBoxIsRefused) {
  const std::string inverted =
      "Car 0.00 0 -1.57 629.75 156.40 599.41 189.25 1.73 1.82 4.43 1.00 1.65 20.00 -1.59 0.9";
  const std::string e = errorOf<IoError>([&] { parseKittiLabelLine(inverted, "r.txt", 4); });
  EXPECT_TRUE(has(e, "r.txt:4") && has(e, "bbox_right")) << e;
  const std::string upside_down =
      "Car 0.00 0 -1.57 599.41 189.25 629.75 156.40 1.73 1.82 4.43 1.00 1.65 20.00 -1.59";
  EXPECT_TRUE(
      has(errorOf<IoError>([&] { parseKittiLabelLine(upside_down, "l.txt", 1); }), "bbox_bottom"));
  // A zero box (results of uncalibrated clouds) is not inverted.
  EXPECT_NO_THROW(parseKittiLabelLine(
      "Car 0.00 0 0.00 0.00 0.00 0.00 0.00 1.73 1.82 4.43 1.00 1.65 20.00 -1.59 0.5"));
}

// Row 4: 15-field lines (no score; or the label folder itself) were scored as results.
TEST(FuzzCarelessInput, ResultsNeedSixteenFields) {
  const fs::path dir = scratch();
  test::writeText((dir / "000001.txt").string(), kCarLine + " 0.5\n" + kCarLine + "\n");
  const std::string e = errorOf<IoError>([&] {
    loadResultFrames(dir.string(), {"000001", "000002"});
  });
  EXPECT_TRUE(has(e, "000001.txt:2") && has(e, "16 fields")) << e;
  test::writeText((dir / "000001.txt").string(), kCarLine + " 0.5\n");
  std::size_t found = 0;
  const std::vector<FrameLabels> r = loadResultFrames(dir.string(), {"000001", "000002"}, &found);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(found, 1u);
  EXPECT_EQ(r[0].objects.size(), 1u);
  EXPECT_TRUE(r[1].objects.empty());
  const std::string labels = kSample + "/label_2";
  EXPECT_TRUE(
      has(errorOf<IoError>([&] { loadResultFrames(labels, listLabelIds(labels)); }), "16 fields"));
}

// Row 2: clouds without an intensity field loaded as intensity 0 with no word; CloudCompare's
// "scalar_Intensity" and other spellings were not read.
TEST(FuzzCarelessInput, IntensityFieldSpellingsAndMissingIntensity) {
  const fs::path dir = scratch();
  auto pcd = [&](const std::string& name, const std::string& fields, const std::string& size,
                 const std::string& type, const std::string& row) {
    const std::string n = std::to_string(std::count(fields.begin(), fields.end(), ' ') + 1);
    std::string count = "1";
    for (int i = 1; i < std::stoi(n); ++i) count += " 1";
    test::writeText((dir / name).string(), "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + size +
                                               "\nTYPE " + type + "\nCOUNT " + count +
                                               "\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n" + row +
                                               "\n");
    return (dir / name).string();
  };
  pcl::PointCloud<pcl::PointXYZI> c;
  CloudLoadStats s =
      loadPointCloud(pcd("cc.pcd", "x y z scalar_Intensity", "4 4 4 4", "F F F F", "1 2 3 77"), c);
  EXPECT_TRUE(s.has_intensity);
  EXPECT_EQ(s.intensity_field, "scalar_Intensity");
  EXPECT_EQ(c[0].intensity, 77.0f);
  // Ouster: "intensity" is read, "reflectivity" is not (docs/reliability.md).
  s = loadPointCloud(pcd("os.pcd", "x y z intensity t reflectivity ring ambient range",
                         "4 4 4 4 4 2 2 2 4", "F F F F U U U U U", "1 2 3 900 0 40 7 5 9"),
                     c);
  EXPECT_EQ(s.intensity_field, "intensity");
  EXPECT_EQ(c[0].intensity, 900.0f);
  for (const std::string f : {"xyz.pcd", "rgb.pcd", "refl.pcd"}) {
    const std::string p = f == "xyz.pcd" ? pcd(f, "x y z", "4 4 4", "F F F", "1 2 3")
                          : f == "rgb.pcd"
                              ? pcd(f, "x y z rgb", "4 4 4 4", "F F F F", "1 2 3 0")
                              : pcd(f, "x y z reflectivity", "4 4 4 2", "F F F U", "1 2 3 40");
    s = loadPointCloud(p, c);
    EXPECT_FALSE(s.has_intensity) << f;
    EXPECT_EQ(c[0].intensity, 0.0f) << f;
  }
  test::writeText((dir / "colour.ply").string(),
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
                  "y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar "
                  "blue\nend_header\n1 2 3 255 0 0\n");
  EXPECT_FALSE(loadPointCloud((dir / "colour.ply").string(), c).has_intensity);
  test::writeText((dir / "cc.ply").string(),
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
                  "y\nproperty float z\nproperty float scalar_Intensity\nend_header\n1 2 3 5\n");
  s = loadPointCloud((dir / "cc.ply").string(), c);
  EXPECT_TRUE(s.has_intensity);
  EXPECT_EQ(c[0].intensity, 5.0f);
}

// Row 1 (readers): the load reports the intensity range, so a 0-255 cloud is visible as one.
TEST(FuzzCarelessInput, ReaderReportsTheIntensityRange) {
  const fs::path dir = scratch();
  pcl::PointCloud<pcl::PointXYZI> c;
  const CloudLoadStats kitti = loadPointCloud(kSample + "/velodyne/000000.bin", c);
  EXPECT_TRUE(kitti.has_intensity);
  EXPECT_GE(kitti.intensity_min, 0.0f);
  EXPECT_LE(kitti.intensity_max, 1.0f);
  EXPECT_GT(kitti.intensity_max, 0.5f);
  for (auto& p : c) p.intensity *= 255.0f;
  savePointCloud((dir / "x255.bin").string(), c);
  const CloudLoadStats scaled = loadPointCloud((dir / "x255.bin").string(), c);
  EXPECT_GT(scaled.intensity_max, 128.0f);
}

// Row 1 (detector): a 0-255 cloud turned 13 detections into 1,690 with no word.
TEST(FuzzCarelessInput, DetectorRefusesIntensityOffTheModelsScale) {
  Model m = test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 10.0f);
  // The template scores occupancy only: give the mean-intensity channel a weight, so the scale
  // changes the scores.
  m.network->layer(0).weights()[kIntensityMean] = 1.0f;
  EXPECT_EQ(m.metadata.intensity_scale, 1.0f);  // KITTI reflectance in [0, 1]
  Vote3DeepDetector<pcl::PointXYZI> det;
  std::vector<Detection> reference, d;
  test::useTemplateModel(det, m, boxCloud(1.0f));
  det.detect(reference);
  ASSERT_FALSE(reference.empty());
  det.setInputCloud(boxCloud(255.0f));
  // KITTI's scale given explicitly is strict (the default, auto, scales the cloud: issue 36).
  det.setIntensityScale(1.0f);
  const std::string e = errorOf<std::runtime_error>([&] { det.detect(d); });
  EXPECT_TRUE(has(e, "[0, 255]") && has(e, "[0, 1]") && has(e, "setIntensityScale") &&
              has(e, "--intensity-scale"))
      << e;
  for (const float scale : {255.0f, kAutoIntensityScale}) {
    det.setIntensityScale(scale);
    det.detect(d);
    ASSERT_EQ(d.size(), reference.size()) << scale;
    for (std::size_t i = 0; i < d.size(); ++i)
      EXPECT_NEAR(d[i].score, reference[i].score, 1e-3f * std::abs(reference[i].score));
  }
  det.setInputCloud(boxCloud(65535.0f));
  det.detect(d);  // auto: a 16-bit range
  EXPECT_EQ(d.size(), reference.size());
  EXPECT_THROW(det.setIntensityScale(-1.0f), std::invalid_argument);
  // A model trained on another scale runs clouds of that scale unchanged.
  EXPECT_EQ(autoIntensityScale({0.0f, 3.0f, 200.0f}), 255.0f);
  EXPECT_EQ(autoIntensityScale({0.0f, 0.3f, 1.0f}), 1.0f);
  EXPECT_EQ(autoIntensityScale({0.0f, 300.0f, 40000.0f}), 65535.0f);
  EXPECT_THROW(autoIntensityScale({0.0f, 1e6f}), std::runtime_error);
}

// Row 1 (model files): the scale a model was trained on is recorded; files without it (the
// bundled ones) load as KITTI's [0, 1].
TEST(FuzzCarelessInput, ModelFileRecordsTheIntensityScale) {
  for (const char* f : {"car", "pedestrian", "cyclist"})
    EXPECT_EQ(loadModel(std::string(VOTE3DEEP_DATA_DIR) + "/models/" + f + ".v3dmodel")
                  .metadata.intensity_scale,
              1.0f);
  Model m = test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 10.0f);
  m.metadata.intensity_scale = 255.0f;
  EXPECT_EQ(parseModel(serializeModel(*m.network, m.metadata), "m").metadata.intensity_scale,
            255.0f);
  m.metadata.intensity_scale = 0.0f;
  EXPECT_THROW(serializeModel(*m.network, m.metadata), std::invalid_argument);
}

// Row 10: crafted models with a valid checksum loaded: a weight of 3e38, a cell size of 1e6
// or 1e-6, a 1e9 m box.
TEST(FuzzCarelessInput, ModelValuesOutOfBoundsAreRefused) {
  EXPECT_NO_THROW(parseModel(craftedModel([](nlohmann::json&) {}), "ok"));
  const struct {
    std::function<void(nlohmann::json&)> edit;
    const char* field;
  } cases[] = {
      {[](nlohmann::json& h) { h["metadata"]["cell_size"] = 1e6; }, "cell_size"},
      {[](nlohmann::json& h) { h["metadata"]["cell_size"] = 1e-6; }, "cell_size"},
      {[](nlohmann::json& h) { h["metadata"]["box"]["length"] = 1e9; }, "box"},
      {[](nlohmann::json& h) { h["metadata"]["score_threshold"] = 1e30; }, "score_threshold"},
      {[](nlohmann::json& h) { h["metadata"]["intensity_scale"] = 1e30; }, "intensity_scale"},
  };
  for (const auto& c : cases) {
    const std::string e = errorOf<ModelFileError>([&] { parseModel(craftedModel(c.edit), "m"); });
    EXPECT_TRUE(has(e, c.field)) << e;
  }
  const std::string w = errorOf<ModelFileError>(
      [&] { parseModel(craftedModel([](nlohmann::json&) {}, 3e38f), "m"); });
  EXPECT_TRUE(has(w, "parameter 0") && has(w, "magnitude")) << w;
}

// Row 16: one flipped byte in the JSON header gave the JSON library's message; a folder named
// x.v3dmodel gave basic_filebuf's.
TEST(FuzzCarelessInput, DamagedModelHeaderIsAChecksumMismatch) {
  const fs::path dir = scratch();
  std::vector<std::uint8_t> b = craftedModel([](nlohmann::json&) {});
  b[17] ^= 0x20;  // inside the JSON header: '"' becomes '\002' or similar
  const std::string e = errorOf<ModelFileError>([&] { parseModel(b, "m.v3dmodel"); });
  EXPECT_TRUE(has(e, "m.v3dmodel") && has(e, "checksum mismatch")) << e;
  fs::create_directories(dir / "x.v3dmodel");
  const std::string f = errorOf<ModelFileError>([&] { loadModel((dir / "x.v3dmodel").string()); });
  EXPECT_TRUE(has(f, "x.v3dmodel") && has(f, "folder")) << f;
}

// Rows 14, 15: a symbolic-link loop in a folder aborted the whole listing with a raw
// filesystem error; a dangling *.bin link was ignored silently.
TEST(FuzzCarelessInput, LinkLoopsAndDanglingLinksInAFolderAreNamed) {
  const fs::path dir = scratch();
  fs::copy_file(kSample + "/velodyne/000000.bin", dir / "a.bin");
  fs::create_symlink("loop2.bin", dir / "loop1.bin");
  fs::create_symlink("loop1.bin", dir / "loop2.bin");
  fs::create_symlink("self", dir / "self");
  fs::create_symlink("gone.bin", dir / "dangling.bin");
  const FrameSource src(dir.string());
  EXPECT_EQ(src.ids(), std::vector<std::string>{"a"});
  std::vector<std::string> names;
  for (const auto& u : src.unreadableEntries()) {
    names.push_back(fs::path(u.path).filename().string());
    EXPECT_TRUE(has(u.message, fs::path(u.path).filename() == "dangling.bin"
                                   ? "dangling symbolic link"
                                   : "symbolic link loop"))
        << u.message;
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"dangling.bin", "loop1.bin", "loop2.bin", "self"}));
  // A loop given as the folder itself is described as one.
  const std::string e = errorOf<IoError>([&] { FrameSource((dir / "self").string()); });
  EXPECT_TRUE(has(e, "symbolic link loop")) << e;
}

// Row 18: a crop volume of zero (or negative) size was accepted and gave no detections.
TEST(FuzzCarelessInput, ZeroCropVolumeIsRefused) {
  Vote3DeepDetector<pcl::PointXYZI> det;
  EXPECT_THROW(det.setCropBox(Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()),
               std::invalid_argument);
  EXPECT_THROW(det.setCropBox(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 0)),
               std::invalid_argument);
  EXPECT_NO_THROW(det.setCropBox(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 1)));
}

// The readers' point cap is what this machine can hold: a cloud that cannot fit in memory is
// refused from its header, before anything is allocated.
TEST(FuzzCarelessInput, PointCapIsWhatTheMachineHolds) {
  const double memory =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  EXPECT_LE(static_cast<double>(maxCloudPoints()) * kCloudBytesPerPoint, memory);
  EXPECT_GT(maxCloudPoints(), 10000000u);  // ~100 KITTI frames at least
  const fs::path dir = scratch();
  // A (sparse) .bin one point over the cap: refused from its size, nothing allocated.
  { std::ofstream f(dir / "huge.bin", std::ios::binary); }
  fs::resize_file(dir / "huge.bin", 16 * (maxCloudPoints() + 1));
  pcl::PointCloud<pcl::PointXYZI> c;
  test::expectIoError([&] { loadPointCloud((dir / "huge.bin").string(), c); },
                      {"huge.bin", "this machine's memory holds"});
  fs::remove(dir / "huge.bin");
}
