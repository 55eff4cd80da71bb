// DefaultRefinement: the refinement after NMS a model file without one gets in the apps.
//
// Model files carry the refinement their detections want (ModelMetadata::refinement).  Files
// written before they did (and files whose trainer wrote none) name none; the library's
// detector refines nothing for them, as it did before, and the apps (vote3deep_detect,
// vote3deep_demo, the ROS node) give them the refinement they gave every model by class name
// before model files carried it: Car the box fit with KITTI's car label convention as the size
// prior, Pedestrian and Cyclist the centre refinement, other classes none.  So old files and
// users' files behave as before in both.  docs/detection.md ("Refinements in the model file").
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"

namespace pcl_vote3deep {

/// The classes refined so where a model file names no refinement (docs/detection.md): the box
/// fit Car, the heading Car (cyclists lose by it), the centre Pedestrian and Cyclist.
std::vector<std::string> defaultBoxFitClasses();
std::vector<std::string> defaultHeadingRefinementClasses();
std::vector<std::string> defaultCentreRefinementClasses();

/// The refinement of `class_name` (case-sensitive, as the label files spell classes): a class of
/// defaultBoxFitClasses() the box fit with its KITTI label convention (kittiLabelConvention) as
/// the size prior, else a class of defaultHeadingRefinementClasses() the heading refinement, else
/// one of defaultCentreRefinementClasses() the centre refinement, else none.
ModelRefinement defaultRefinement(const std::string& class_name);

/// `metadata`'s refinement, or defaultRefinement of its class where the file names none.
ModelRefinement refinementOrDefault(const ModelMetadata& metadata);

/// Gives each box-fit class of `detector` without a size prior its KITTI label convention, if
/// any: the apps' prior for --refine-box of a model without one (the detector has none).
template <typename Detector>
void supplyDefaultBoxFitPriors(Detector& detector) {
  for (const std::string& c : detector.getBoxFit())
    if (!detector.getBoxFitPrior(c))
      if (const auto convention = kittiLabelConvention(c)) detector.setBoxFitPrior(c, *convention);
}

}  // namespace pcl_vote3deep
