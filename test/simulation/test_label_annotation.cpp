// The simulator's labels against KITTI's: per class the mean label length, width and height of
// simulated objects (as KittiLabeler labels them in view, annotated the annotators' way) lie
// within 10 % of the real labels in data/ and of the public KITTI means
// (kitti/kitti_label_convention.h); the annotated box holds the object and keeps its centre.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"
#include "pcl_vote3deep/simulation/label_annotation.h"
#include "pcl_vote3deep/simulation/object_factory.h"
#include "pcl_vote3deep/simulation/scene_generator.h"
#include "pcl_vote3deep/simulation/simulation_config.h"

using namespace pcl_vote3deep;
namespace fs = std::filesystem;

namespace {

struct SizeStats {
  std::array<double, 3> sum{0, 0, 0};  // length, width, height
  int n = 0;
  void add(const KittiObject& o) {
    sum[0] += o.length;
    sum[1] += o.width;
    sum[2] += o.height;
    ++n;
  }
  double mean(int d) const { return sum[d] / n; }
};

const char* kClasses[] = {"Car", "Pedestrian", "Cyclist"};

// Every real label of the frames in data/ (kitti_sample, kitti_extra, kitti_extra2).
std::map<std::string, SizeStats> realLabelSizes() {
  std::map<std::string, SizeStats> out;
  for (const auto& set : fs::directory_iterator(VOTE3DEEP_DATA_DIR)) {
    const fs::path labels = set.path() / "label_2";
    if (set.path().filename().string().rfind("kitti_", 0) != 0 || !fs::is_directory(labels))
      continue;
    for (const auto& f : fs::directory_iterator(labels))
      for (const KittiObject& o : readKittiLabels(f.path().string())) out[o.type].add(o);
  }
  return out;
}

// Labels of the simulated scenes of seeds 1-2 with the pedestrian- and cyclist-rich class mix
// (data/simulation/vru_rich.json), every labelled object in the camera's view labelled as
// KittiLabeler::label does (its annotation generator), visibility and returns aside.
std::map<std::string, SizeStats> simulatedLabelSizes() {
  const SimulationConfig config =
      loadSimulationConfig(std::string(VOTE3DEEP_DATA_DIR) + "/simulation/vru_rich.json");
  const SceneGenerator gen(config.scene);
  const KittiLabeler labeler(defaultKittiCalibration());
  std::map<std::string, SizeStats> out;
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    for (int frame = 0; frame < 30; ++frame) {
      const Scene scene = gen.generate(seed, frame);
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        SimRandom annotation = annotationRandom(seed, i);
        const auto l = labeler.labelObject(scene.objects[i], 1.0f, 100, &scene, &annotation);
        if (l && l->type != "DontCare") out[l->type].add(*l);
      }
    }
  return out;
}

}  // namespace

TEST(LabelAnnotation, SimulatedLabelSizesMatchTheRealOnes) {
  const auto real = realLabelSizes();
  const auto sim = simulatedLabelSizes();
  const char* dims[] = {"length", "width", "height"};
  for (const char* c : kClasses) {
    ASSERT_GE(real.at(c).n, 7) << c;
    ASSERT_GE(sim.at(c).n, 100) << c;
    const KittiLabelConvention k = *kittiLabelConvention(c);
    const double kitti[3] = {k.length.mean, k.width.mean, k.height.mean};
    for (int d = 0; d < 3; ++d) {
      std::printf("%-10s %-6s sim %.3f (n %d)  data/ %.3f (n %d)  KITTI %.3f\n", c, dims[d],
                  sim.at(c).mean(d), sim.at(c).n, real.at(c).mean(d), real.at(c).n, kitti[d]);
      EXPECT_NEAR(sim.at(c).mean(d) / real.at(c).mean(d), 1.0, 0.10) << c << " " << dims[d];
      EXPECT_NEAR(sim.at(c).mean(d) / kitti[d], 1.0, 0.10) << c << " " << dims[d];
    }
  }
}

TEST(LabelAnnotation, BoxHoldsTheBodyAndKeepsItsCentre) {
  SimRandom shapes(7);
  for (int i = 0; i < 200; ++i) {
    for (ObjectClass c : {ObjectClass::Pedestrian, ObjectClass::Cyclist, ObjectClass::Car}) {
      const OrientedBox tight = ObjectFactory::makeRandom(c, shapes).labelBox();
      SimRandom a = annotationRandom(3, static_cast<std::uint64_t>(i));
      const OrientedBox box = annotatedLabelBox(tight, c, a);
      EXPECT_GE(box.length, tight.length);
      EXPECT_GE(box.width, tight.width);
      EXPECT_EQ(box.height, tight.height);
      EXPECT_EQ(box.bottom_center, tight.bottom_center);
      EXPECT_EQ(box.yaw, tight.yaw);
      if (c == ObjectClass::Car) {  // cars are boxed tight
        EXPECT_EQ(box.length, tight.length);
        EXPECT_EQ(box.width, tight.width);
      }
      if (c == ObjectClass::Cyclist) {
        EXPECT_EQ(box.length, tight.length);  // the bicycle
      }
      // Deterministic in (seed, index).
      SimRandom again = annotationRandom(3, static_cast<std::uint64_t>(i));
      EXPECT_EQ(annotatedLabelBox(tight, c, again).length, box.length);
    }
  }
}

TEST(LabelAnnotation, ConventionOfTheEvaluatedClassesOnly) {
  EXPECT_TRUE(kittiLabelConvention("car"));
  EXPECT_NEAR(kittiLabelConvention("Pedestrian")->length.mean, 0.84f, 1e-6);
  EXPECT_NEAR(kittiLabelConvention("Cyclist")->width.mean, 0.60f, 1e-6);
  EXPECT_FALSE(kittiLabelConvention("Van"));
  EXPECT_FALSE(kittiLabelConvention("DontCare"));
}

// KITTI's annotators label far cars well under the benchmark's 25 px (a third of the real cars in
// data/, out to 75 m); so does the simulator (revision 6), as often as the real labels within a
// loose margin (46 real cars: the real shares themselves are uncertain by ~7 points).  Revision
// 5's rule (DontCare under 25 px) gave 0 % under 25 px and 8 % beyond 40 m.
TEST(LabelAnnotation, FarCarsAreLabelledAsOftenAsInTheRealLabels) {
  const auto shares = [](const std::vector<KittiObject>& labels) {
    int n = 0, small = 0, far = 0;
    for (const KittiObject& o : labels) {
      if (o.type != "Car") continue;
      ++n;
      small += o.bboxHeight() < 25.0f;
      far += o.location.z() > 40.0f;
    }
    return std::array<double, 3>{static_cast<double>(n), static_cast<double>(small) / n,
                                 static_cast<double>(far) / n};
  };
  std::vector<KittiObject> real;
  for (const auto& set : fs::directory_iterator(VOTE3DEEP_DATA_DIR)) {
    const fs::path labels = set.path() / "label_2";
    if (set.path().filename().string().rfind("kitti_", 0) != 0 || !fs::is_directory(labels))
      continue;
    for (const auto& f : fs::directory_iterator(labels))
      for (const KittiObject& o : readKittiLabels(f.path().string())) real.push_back(o);
  }
  const FrameSimulator sim(SimulationConfig(), defaultKittiCalibration());
  std::vector<KittiObject> simulated;
  for (int f = 0; f < 24; ++f)
    for (const KittiObject& o : sim.simulate(5, f).labels) simulated.push_back(o);
  const auto r = shares(real), s = shares(simulated);
  std::printf(
      "labelled cars: real %g (%.1f %% under 25 px, %.1f %% beyond 40 m), simulated %g "
      "(%.1f %%, %.1f %%)\n",
      r[0], 100 * r[1], 100 * r[2], s[0], 100 * s[1], 100 * s[2]);
  ASSERT_GE(r[0], 40);
  ASSERT_GE(s[0], 100);
  EXPECT_NEAR(s[1], r[1], 0.15);
  EXPECT_NEAR(s[2], r[2], 0.15);
}
