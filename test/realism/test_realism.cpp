// Realism comparison: simulated frames against the real KITTI sample frames on points per frame,
// ground-return fraction, reflectance (histogram distance and mean) and points per car at
// 10-20 m.  The tolerances are the aim (each within 25% of the real frames' values).
// The side-by-side tables are recorded as test properties (realism_table, realism_table_hybrid);
// scripts/realism_tables.sh writes them to Markdown files (docs/simulation.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/realism/realism_statistics.h"
#include "pcl_vote3deep/realism/sim_to_real_statistics.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/hybrid_frame_generator.h"
#include "pcl_vote3deep/simulation/sim_random.h"

using namespace pcl_vote3deep;

namespace {

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";

KittiObject makeLabel(float x, float y, float z, float h, float w, float l, float ry) {
  KittiObject o;
  o.type = "Car";
  o.location = Eigen::Vector3f(x, y, z);
  o.height = h;
  o.width = w;
  o.length = l;
  o.rotation_y = ry;
  return o;
}

}  // namespace

TEST(RealismStatistics, CountsPointsInsideARotatedLabelBox) {
  // Identity calibration: rect frame = velodyne frame (x right? no: just the same axes), so
  // the box is axis-aligned in "rect" coordinates with y as the vertical (down) axis.
  const KittiCalibration calib;
  const KittiObject label = makeLabel(10, 0, 5, 1.5f, 2.0f, 4.0f, 0.5f);
  const Eigen::Matrix<double, 3, 8> c = calib.boxCornersVelodyne(label);
  const Eigen::Vector3d c0 = c.col(0), e1 = c.col(1) - c0, e2 = c.col(3) - c0, e3 = c.col(4) - c0;
  pcl::PointCloud<pcl::PointXYZI> cloud;
  SimRandom rng(5);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const double s = rng.uniform(-0.5, 1.5), t = rng.uniform(-0.5, 1.5), u = rng.uniform(-0.5, 1.5);
    const Eigen::Vector3d p = c0 + s * e1 + t * e2 + u * e3;
    pcl::PointXYZI q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    cloud.push_back(q);
    // Reference: inside the box grown by 0.1 m sideways and on top, above 0.2 m clearance.
    const double ls = s * e1.norm(), lt = t * e2.norm(), lu = u * e3.norm();
    if (ls >= -0.1 && ls <= e1.norm() + 0.1 && lt >= -0.1 && lt <= e2.norm() + 0.1 && lu >= 0.2 &&
        lu <= e3.norm() + 0.1)
      ++inside;
  }
  RealismStatistics stats;
  EXPECT_EQ(stats.pointsInBox(cloud, label, calib), inside);
  EXPECT_GT(inside, 100);
}

TEST(RealismStatistics, HistogramAndGroundFractionOfAKnownCloud) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  SimRandom rng(9);
  for (int i = 0; i < 3000; ++i) {  // ground, reflectance 0.15
    pcl::PointXYZI p;
    p.x = static_cast<float>(rng.uniform(3, 30));
    p.y = static_cast<float>(rng.uniform(-15, 15));
    p.z = -1.73f;
    p.intensity = 0.15f;
    cloud.push_back(p);
  }
  for (int i = 0; i < 1000; ++i) {  // a wall, reflectance 0.55
    pcl::PointXYZI p;
    p.x = static_cast<float>(rng.uniform(3, 30));
    p.y = 15.0f;
    p.z = static_cast<float>(rng.uniform(-1.0, 3.0));
    p.intensity = 0.55f;
    cloud.push_back(p);
  }
  RealismStatistics stats;
  const FrameStatistics f = stats.compute(cloud, {}, KittiCalibration());
  EXPECT_EQ(f.points, 4000u);
  EXPECT_NEAR(f.ground_fraction, 0.75, 1e-9);
  ASSERT_EQ(f.reflectance_histogram.size(), 10u);
  EXPECT_NEAR(f.reflectance_histogram[1], 0.75, 1e-9);
  EXPECT_NEAR(f.reflectance_histogram[5], 0.25, 1e-9);
  EXPECT_NEAR(f.mean_reflectance, 0.75 * 0.15 + 0.25 * 0.55, 1e-6);
  std::vector<double> other(10, 0.0);
  other[1] = 0.25;
  other[5] = 0.75;
  EXPECT_NEAR(histogramDistance(f.reflectance_histogram, other), 0.5, 1e-9);
  EXPECT_NEAR(histogramDistance(other, other), 0.0, 1e-12);
}

namespace {

/// The real sample's summary: frame statistics on the six full 360-degree scans, objects from
/// all eight labelled frames (the cropped ones keep the camera view, where the labels are).
RealismSummary realSummary(const RealismStatistics& stats) {
  FrameSource real(kSample);
  std::vector<FrameStatistics> real_frames, real_objects_only;
  for (const std::string& id : real.ids()) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    real.loadCloud(id, cloud);
    const auto labels = real.loadLabels(id).value_or(std::vector<KittiObject>{});
    const auto calib = real.loadCalibration(id).value();
    FrameStatistics f = stats.compute(cloud, labels, calib);
    if (id <= "000005")
      real_frames.push_back(f);
    else
      real_objects_only.push_back(f);
  }
  EXPECT_EQ(real_frames.size(), 6u);
  RealismSummary real_summary = stats.summarize(real_frames);
  std::vector<FrameStatistics> all = real_frames;
  all.insert(all.end(), real_objects_only.begin(), real_objects_only.end());
  const RealismSummary with_objects = stats.summarize(all);
  real_summary.objects = with_objects.objects;
  real_summary.points_per_object = with_objects.points_per_object;
  real_summary.points_per_object_normalised = with_objects.points_per_object_normalised;
  real_summary.object_mean_range = with_objects.object_mean_range;
  return real_summary;
}

}  // namespace

// Objects by range against a straightforward reference: each bin's objects counted, their
// returns sorted, the median the middle (or the mean of the two middle) values, the quartiles the
// nearest-rank elements ceil(n / 4) and ceil(3 n / 4).
TEST(RealismStatistics, ObjectsByRangeMatchAReferenceCount) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> range(0.0f, 90.0f);
  std::uniform_int_distribution<int> points(0, 3000), occlusion(0, 3);
  std::vector<ObjectPointCount> objects(300);
  for (ObjectPointCount& o : objects) {
    o.type = "Car";
    o.range = range(rng);
    o.points = points(rng);
    o.occlusion = occlusion(rng);
  }
  objects[0].range = 20.0f;  // on an edge: the upper bin's
  const std::vector<float> edges{0, 20, 40, 60};
  const auto rows = objectsByRange(objects, edges);
  ASSERT_EQ(rows.size(), 4u);
  int total = 0;
  for (std::size_t b = 0; b < rows.size(); ++b) {
    const float lo = edges[b], hi = b + 1 < edges.size() ? edges[b + 1] : 1e9f;
    std::vector<int> in;
    int occluded = 0;
    for (const ObjectPointCount& o : objects)
      if (o.range >= lo && o.range < hi) {
        in.push_back(o.points);
        occluded += o.occlusion > 0;
      }
    std::sort(in.begin(), in.end());
    const std::size_t n = in.size();
    ASSERT_GT(n, 4u);
    EXPECT_EQ(rows[b].objects, static_cast<int>(n));
    EXPECT_EQ(rows[b].min_m, lo);
    const double med = n % 2 ? in[n / 2] : 0.5 * (in[n / 2 - 1] + in[n / 2]);
    EXPECT_DOUBLE_EQ(rows[b].median_points, med);
    EXPECT_EQ(rows[b].q1_points, in[(n + 3) / 4 - 1]);
    EXPECT_EQ(rows[b].q3_points, in[(3 * n + 3) / 4 - 1]);
    EXPECT_DOUBLE_EQ(rows[b].occluded_share, static_cast<double>(occluded) / n);
    total += rows[b].objects;
  }
  EXPECT_EQ(total, 300);
  EXPECT_TRUE(std::isinf(rows.back().max_m));
  const std::string table = objectsByRangeMarkdownTable(rows);
  EXPECT_NE(table.find("| 20-40 m | " + std::to_string(rows[1].objects) + " | "),
            std::string::npos);
  EXPECT_NE(table.find("| 60+ m | "), std::string::npos);
  // An empty bin, and bad edges.
  EXPECT_NE(objectsByRangeMarkdownTable(objectsByRange({}, {0, 10})).find("| 0-10 m | 0 | - | - |"),
            std::string::npos);
  EXPECT_THROW(objectsByRange(objects, {}), std::invalid_argument);
  EXPECT_THROW(objectsByRange(objects, {20, 10}), std::invalid_argument);
}

TEST(RealismComparison, SimulatedFramesMatchTheRealSampleFrames) {
  RealismStatistics stats;
  const RealismSummary real_summary = realSummary(stats);
  ASSERT_GE(real_summary.objects, 2);

  // Simulated: the shipped defaults, frames 0..15 of seed 1: more frames for more cars, and on
  // 8 frames the ground fraction depends on the sample's scenes by nearly the tolerance
  // (docs/simulation.md, "Headings").
  const FrameSimulator sim(SimulationConfig(), defaultKittiCalibration());
  std::vector<FrameStatistics> sim_frames;
  for (int i = 0; i < 16; ++i) {
    const SimulatedFrame f = sim.simulate(1, i);
    sim_frames.push_back(stats.compute(f.cloud, f.labels, sim.calibration()));
  }
  const RealismSummary sim_summary = stats.summarize(sim_frames);
  ASSERT_GE(sim_summary.objects, 2);

  const std::vector<RealismRow> rows = compareRealism(real_summary, sim_summary, 0.25);
  RecordProperty("realism_table", realismMarkdownTable(rows, real_summary, sim_summary));
  for (const auto& row : rows)
    EXPECT_TRUE(row.within()) << row.quantity << ": real " << row.real << ", simulated "
                              << row.simulated << ", difference " << row.difference;
}

TEST(RealismComparison, HybridFramesMatchTheRealSampleFrames) {
  // Hybrid frames: simulated objects inserted into the six full real scans.  The background is
  // real, so the frame statistics must stay close.  The inserted cars are counted like real ones
  // but only reported: the two real reference cars are seen end-on, inserted cars at all
  // aspects (a car seen obliquely shows its side too); the aspect-controlled comparison is
  // HybridFrame.SimulatedCarInPlaceOfARealCarGetsAsManyPoints.
  RealismStatistics stats;
  const RealismSummary real_summary = realSummary(stats);
  FrameSource real(kSample);
  HybridParameters params;
  params.min_objects = 6;
  params.max_objects = 10;
  params.max_range = 30.0f;
  const HybridFrameGenerator gen(SimulationConfig(), params);
  std::vector<FrameStatistics> frames;
  for (int seed = 1; seed <= 1; ++seed)
    for (const std::string id : {"000000", "000001", "000002", "000003", "000004", "000005"}) {
      pcl::PointCloud<pcl::PointXYZI> cloud;
      real.loadCloud(id, cloud);
      const auto labels = real.loadLabels(id).value();
      const auto calib = real.loadCalibration(id).value();
      const HybridFrame h = gen.generate(cloud, labels, calib, seed, std::stoi(id));
      // Only the inserted objects count as objects here (the real ones are in the real column).
      std::vector<KittiObject> inserted(h.frame.labels.begin() + labels.size(),
                                        h.frame.labels.end());
      frames.push_back(stats.compute(h.frame.cloud, inserted, calib));
    }
  const RealismSummary hybrid = stats.summarize(frames);
  ASSERT_GE(hybrid.objects, 2);
  std::vector<RealismRow> rows = compareRealism(real_summary, hybrid, 0.25);
  for (auto& row : rows)  // reported, see above
    if (row.quantity.rfind("points per object", 0) == 0) row.informational = true;
  RecordProperty("realism_table_hybrid",
                 realismMarkdownTable(rows, real_summary, hybrid, "hybrid"));
  int compared = 0;
  for (const auto& row : rows) {
    compared += !row.informational;
    EXPECT_TRUE(row.within()) << row.quantity << ": real " << row.real << ", hybrid "
                              << row.simulated << ", difference " << row.difference;
  }
  EXPECT_EQ(compared, 4);
}

// The twin statistics share one interface (FrameSetStatistics): one walk over a folder, written
// once against it, gives either class's summary, the same as calling the class itself.
template <typename P, typename F, typename S>
S summarizeFolder(const FrameSetStatistics<P, F, S>& stats, const std::string& dir) {
  const FrameSource src(dir);
  std::vector<F> frames;
  for (const std::string& id : src.ids()) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    src.loadCloud(id, cloud);
    frames.push_back(stats.compute(cloud, src.loadLabels(id).value_or(std::vector<KittiObject>{}),
                                   src.loadCalibration(id).value_or(KittiCalibration())));
  }
  return stats.summarize(frames);
}

TEST(FrameSetStatistics, OneWalkSummarizesEitherTwin) {
  const std::string dir = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";
  const FrameSource src(dir);
  RealismParameters rp;
  rp.object_min_points = 1;
  const RealismStatistics realism(rp);
  EXPECT_EQ(realism.getParameters().object_min_points, 1);
  const SimToRealStatistics sim_to_real;
  const RealismSummary r = summarizeFolder(realism, dir);
  const SimToRealSummary s = summarizeFolder(sim_to_real, dir);
  EXPECT_EQ(r.frames, static_cast<int>(src.ids().size()));
  EXPECT_EQ(s.frames, static_cast<int>(src.ids().size()));
  EXPECT_GT(r.points_per_frame, 1000.0);
  // The same figures as the class's own calls on the first frame.
  pcl::PointCloud<pcl::PointXYZI> cloud;
  src.loadCloud(src.ids()[0], cloud);
  const auto labels = src.loadLabels(src.ids()[0]).value_or(std::vector<KittiObject>{});
  const auto calib = src.loadCalibration(src.ids()[0]).value_or(KittiCalibration());
  const FrameStatistics direct = realism.compute(cloud, labels, calib);
  const FrameStatistics& generic =
      static_cast<const FrameSetStatistics<RealismParameters, FrameStatistics, RealismSummary>&>(
          realism)
          .compute(cloud, labels, calib);
  EXPECT_EQ(direct.points, generic.points);
  EXPECT_EQ(direct.ground_points, generic.ground_points);
  EXPECT_EQ(direct.objects.size(), generic.objects.size());
}
