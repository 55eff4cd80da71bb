// Runs the vote3deep_features app on every sample frame and checks the PCD it writes against
// the brute-force reference; bad input must give a non-zero exit status.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/reference_features_test_support.h"
#include "pcl_vote3deep/features/point_types.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace {

namespace fs = std::filesystem;
using FeatureCloud = pcl::PointCloud<pcl_vote3deep::VoxelFeature>;

fs::path outDir() {
  const fs::path d = fs::path(VOTE3DEEP_BINARY_DIR) / "test_features_app";
  fs::create_directories(d);
  return d;
}

/// Runs the app with args; returns its exit status (-1 if it did not exit normally).
int runApp(const std::string& args, const std::string& log) {
  const std::string cmd =
      std::string("\"") + VOTE3DEEP_FEATURES_APP + "\" " + args + " > \"" + log + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::vector<fs::path> sampleFrames() {
  std::vector<fs::path> files;
  for (const auto& e :
       fs::directory_iterator(fs::path(VOTE3DEEP_DATA_DIR) / "kitti_sample" / "velodyne"))
    if (e.path().extension() == ".bin") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void expectPcdMatches(const FeatureCloud& pcd, const std::vector<vote3deep_test::RefCell>& ref,
                      double cell, bool centroids, const std::string& what) {
  ASSERT_EQ(pcd.size(), ref.size()) << what;
  int bad = 0;
  for (std::size_t r = 0; r < ref.size() && bad < 10; ++r) {
    const auto& p = pcd[r];
    double pos[3];
    for (int a = 0; a < 3; ++a)
      pos[a] = centroids ? ref[r].centroid[a] : (ref[r].coord[a] + 0.5) * cell;
    const float got[9] = {
        p.x,        p.y,        p.z,        p.occupancy, p.intensity_mean, p.intensity_variance,
        p.c_linear, p.c_planar, p.c_scatter};
    const double want[9] = {pos[0],      pos[1],      pos[2],      ref[r].f[0], ref[r].f[1],
                            ref[r].f[2], ref[r].f[3], ref[r].f[4], ref[r].f[5]};
    for (int k = 0; k < 9; ++k)
      if (!(std::abs(got[k] - want[k]) <= 1e-4)) {
        ADD_FAILURE() << what << ": point " << r << " field " << k << ": " << got[k] << " vs "
                      << want[k];
        ++bad;
      }
  }
}

TEST(VoxelFeaturesApp, EverySampleFrameMatchesIndependentComputation) {
  const auto frames = sampleFrames();
  ASSERT_EQ(frames.size(), 8u);
  for (const fs::path& f : frames) {
    const fs::path out = outDir() / (f.stem().string() + ".pcd");
    const fs::path log = outDir() / (f.stem().string() + ".log");
    ASSERT_EQ(runApp("\"" + f.string() + "\" \"" + out.string() + "\"", log.string()), 0) << f;
    FeatureCloud pcd;
    ASSERT_EQ(pcl::io::loadPCDFile(out.string(), pcd), 0) << out;
    pcl::PointCloud<pcl::PointXYZI> cloud;
    pcl_vote3deep::loadPointCloud(f.string(), cloud);
    expectPcdMatches(pcd, vote3deep_test::referenceFeatures(cloud, {}), 0.2, false, f.string());
  }
}

TEST(VoxelFeaturesApp, OptionsCellCropYawCentroids) {
  const fs::path f = sampleFrames().front();
  const fs::path out = outDir() / "options.pcd";
  const fs::path log = outDir() / "options.log";
  ASSERT_EQ(runApp("\"" + f.string() + "\" \"" + out.string() +
                       "\" --cell 0.25 --crop -30 -15.5 -3 45 15 1.5 --yaw -0.6 --centroids",
                   log.string()),
            0);
  FeatureCloud pcd;
  ASSERT_EQ(pcl::io::loadPCDFile(out.string(), pcd), 0);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  pcl_vote3deep::loadPointCloud(f.string(), cloud);
  vote3deep_test::RefOptions o;
  o.cell = 0.25;
  o.yaw = -0.6f;
  o.crop = true;
  const float mn[3] = {-30.0f, -15.5f, -3.0f}, mx[3] = {45.0f, 15.0f, 1.5f};
  std::copy(mn, mn + 3, o.crop_min);
  std::copy(mx, mx + 3, o.crop_max);
  expectPcdMatches(pcd, vote3deep_test::referenceFeatures(cloud, o), 0.25, true, "options");
  // The report names the counts.
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("points read:      " + std::to_string(cloud.size())), std::string::npos)
      << text;
  EXPECT_NE(text.find("occupied cells:   " + std::to_string(pcd.size())), std::string::npos)
      << text;
  EXPECT_NE(text.find("points cropped:"), std::string::npos) << text;
}

TEST(VoxelFeaturesApp, EmptyResultWritesAReadablePcd) {
  const fs::path out = outDir() / "empty.pcd";
  const fs::path log = outDir() / "empty.log";
  ASSERT_EQ(runApp("\"" + sampleFrames().front().string() + "\" \"" + out.string() +
                       "\" --crop 1000 1000 1000 1001 1001 1001",
                   log.string()),
            0);
  FeatureCloud pcd;
  pcd.resize(3);
  ASSERT_EQ(pcl::io::loadPCDFile(out.string(), pcd), 0);
  EXPECT_EQ(pcd.size(), 0u);
}

TEST(VoxelFeaturesApp, BadInputFailsWithAMessage) {
  const std::string log = (outDir() / "bad.log").string();
  const std::string out = (outDir() / "bad.pcd").string();
  const std::string frame = sampleFrames().front().string();
  EXPECT_NE(runApp("/nonexistent/cloud.bin \"" + out + "\"", log), 0);
  {
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("/nonexistent/cloud.bin"), std::string::npos) << text;
  }
  // A .bin whose size is not a multiple of 16.
  const fs::path truncated = outDir() / "truncated.bin";
  {
    std::ofstream t(truncated, std::ios::binary);
    t << "0123456789";
  }
  EXPECT_NE(runApp("\"" + truncated.string() + "\" \"" + out + "\"", log), 0);
  EXPECT_NE(runApp("", log), 0);                                             // no arguments
  EXPECT_NE(runApp("\"" + frame + "\"", log), 0);                            // no output
  EXPECT_NE(runApp("\"" + frame + "\" \"" + out + "\" --cell -1", log), 0);  // bad cell
  EXPECT_NE(runApp("\"" + frame + "\" \"" + out + "\" --cell abc", log), 0);
  EXPECT_NE(runApp("\"" + frame + "\" \"" + out + "\" --crop 1 2 3", log), 0);
  EXPECT_NE(runApp("\"" + frame + "\" \"" + out + "\" --crop 1 1 1 0 0 0", log), 0);
  EXPECT_NE(runApp("\"" + frame + "\" \"" + (outDir() / "x.txt").string() + "\"", log), 0);
  EXPECT_NE(runApp("\"" + frame + "\" /nonexistent/dir/out.pcd", log), 0);
  EXPECT_NE(runApp("\"" + frame + "\" \"" + out + "\" --bogus", log), 0);
}

}  // namespace
