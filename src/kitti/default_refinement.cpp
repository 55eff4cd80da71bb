// The apps' refinement of a model file without one (see default_refinement.h).
#include "pcl_vote3deep/kitti/default_refinement.h"

#include <algorithm>
#include <vector>

#include "pcl_vote3deep/detection/box_fit.h"
#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"

namespace pcl_vote3deep {

namespace {
bool listed(const std::vector<std::string>& classes, const std::string& name) {
  return std::find(classes.begin(), classes.end(), name) != classes.end();
}
}  // namespace

std::vector<std::string> defaultBoxFitClasses() { return {"Car"}; }
std::vector<std::string> defaultHeadingRefinementClasses() { return {"Car"}; }
std::vector<std::string> defaultCentreRefinementClasses() { return {"Pedestrian", "Cyclist"}; }

ModelRefinement defaultRefinement(const std::string& class_name) {
  ModelRefinement r;
  const std::optional<KittiLabelConvention> prior = kittiLabelConvention(class_name);
  if (listed(defaultBoxFitClasses(), class_name) && prior) {
    r.method = BoxRefinement::kBoxFit;
    r.size_prior = *prior;
  } else if (listed(defaultHeadingRefinementClasses(), class_name)) {
    r.method = BoxRefinement::kHeading;
  } else if (listed(defaultCentreRefinementClasses(), class_name)) {
    r.method = BoxRefinement::kCentre;
  }
  return r;
}

ModelRefinement refinementOrDefault(const ModelMetadata& metadata) {
  return metadata.refinement ? *metadata.refinement : defaultRefinement(metadata.class_name);
}

}  // namespace pcl_vote3deep
