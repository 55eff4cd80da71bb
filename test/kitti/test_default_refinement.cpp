// defaultRefinement: a model file without a refinement gets, in the apps, what every model got
// by class name before files carried one; the bundled files carry exactly that.
#include <gtest/gtest.h>

#include <string>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/kitti/default_refinement.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"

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

// The bundled models name the refinement their class got before files carried one; the cyclist
// adds the principal-axis heading (issue 34), the others keep their method's own heading.
TEST(DefaultRefinement, BundledModelsCarryTheirClassDefault) {
  for (const std::string name : {"car", "pedestrian", "cyclist"}) {
    const Model m = loadModel(std::string(VOTE3DEEP_DATA_DIR) + "/models/" + name + ".v3dmodel");
    ASSERT_TRUE(m.metadata.refinement.has_value()) << name;
    const ModelRefinement want = defaultRefinement(m.metadata.class_name);
    EXPECT_EQ(m.metadata.refinement->method, want.method) << name;
    expectSamePrior(m.metadata.refinement->size_prior, want.size_prior);
    if (name == "cyclist") {
      ASSERT_TRUE(m.metadata.refinement->heading.has_value());
      EXPECT_EQ(*m.metadata.refinement->heading, HeadingMethod::kPrincipalAxis);
    } else {
      EXPECT_FALSE(m.metadata.refinement->heading.has_value()) << name;
    }
  }
}

// An explicit box fit of a class whose model carries no prior: the detector leaves it unfitted,
// the apps supply KITTI's label convention (supplyDefaultBoxFitPriors); a model's own prior
// stays, and a class without a KITTI convention gets none.
TEST(DefaultRefinement, SuppliesKittiPriorsWhereTheModelHasNone) {
  std::vector<Model> models;
  for (const char* name : {"car", "pedestrian"})
    models.push_back(loadModel(std::string(VOTE3DEEP_DATA_DIR) + "/models/" + name + ".v3dmodel"));
  Model van = models[1];
  van.metadata.class_name = "Van";
  models.push_back(van);
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.setModels(models);
  ASSERT_NE(det.getBoxFitPrior("Car"), nullptr);
  const BoxSizePrior car_prior = *det.getBoxFitPrior("Car");
  expectSamePrior(car_prior, models[0].metadata.refinement->size_prior);
  det.setBoxFit({"Car", "Pedestrian", "Van"});
  EXPECT_EQ(det.getBoxFitPrior("Pedestrian"), nullptr);
  supplyDefaultBoxFitPriors(det);
  ASSERT_NE(det.getBoxFitPrior("Pedestrian"), nullptr);
  expectSamePrior(*det.getBoxFitPrior("Pedestrian"), *kittiLabelConvention("Pedestrian"));
  expectSamePrior(*det.getBoxFitPrior("Car"), car_prior);
  EXPECT_EQ(det.getBoxFitPrior("Van"), nullptr);
  // configureFromModels takes the files' priors again.
  det.configureFromModels();
  EXPECT_EQ(det.getBoxFitPrior("Pedestrian"), nullptr);
}
