// defaultRefinement: a model file without a refinement gets, in the apps, what every model got
// by class name before files carried one; the bundled files carry exactly that.
#include <gtest/gtest.h>

#include <string>

#include "pcl_vote3deep/detection/default_refinement.h"
#include "pcl_vote3deep/io/kitti_label_convention.h"

using namespace pcl_vote3deep;

namespace {

void expectSamePrior(const BoxSizePrior& a, const BoxSizePrior& b) {
  EXPECT_EQ(a.length.mean, b.length.mean);
  EXPECT_EQ(a.length.sd, b.length.sd);
  EXPECT_EQ(a.width.mean, b.width.mean);
  EXPECT_EQ(a.width.sd, b.width.sd);
  EXPECT_EQ(a.height.mean, b.height.mean);
  EXPECT_EQ(a.height.sd, b.height.sd);
}

}  // namespace

TEST(DefaultRefinement, ByClassNameAsTheAppsDidBefore) {
  const ModelRefinement car = defaultRefinement("Car");
  EXPECT_EQ(car.method, BoxRefinement::kBoxFit);
  expectSamePrior(car.size_prior, *kittiLabelConvention("Car"));
  for (const char* vru : {"Pedestrian", "Cyclist"}) {
    const ModelRefinement r = defaultRefinement(vru);
    EXPECT_EQ(r.method, BoxRefinement::kCentre) << vru;
    expectSamePrior(r.size_prior, BoxSizePrior());
  }
  // Other classes, and the class names spelled otherwise than the label files do: none.
  for (const char* other : {"Van", "Truck", "car", ""})
    EXPECT_EQ(defaultRefinement(other).method, BoxRefinement::kNone) << other;
}

TEST(DefaultRefinement, TheFilesRefinementWins) {
  ModelMetadata m;
  m.class_name = "Car";
  EXPECT_EQ(refinementOrDefault(m).method, BoxRefinement::kBoxFit);  // none in the file
  m.refinement = ModelRefinement{BoxRefinement::kCentre, BoxSizePrior()};
  EXPECT_EQ(refinementOrDefault(m).method, BoxRefinement::kCentre);
  m.refinement = ModelRefinement{BoxRefinement::kNone, BoxSizePrior()};
  EXPECT_EQ(refinementOrDefault(m).method, BoxRefinement::kNone);
}

// The bundled models name the refinement their class got before files carried one, so the
// apps' default output is what it was (DetectApp.GoldenOutputs holds it byte for byte).
TEST(DefaultRefinement, BundledModelsCarryTheirClassDefault) {
  for (const char* name : {"car", "pedestrian", "cyclist"}) {
    const Model m = loadModel(std::string(VOTE3DEEP_DATA_DIR) + "/models/" + name + ".v3dmodel");
    ASSERT_TRUE(m.metadata.refinement.has_value()) << name;
    const ModelRefinement want = defaultRefinement(m.metadata.class_name);
    EXPECT_EQ(m.metadata.refinement->method, want.method) << name;
    expectSamePrior(m.metadata.refinement->size_prior, want.size_prior);
  }
}
