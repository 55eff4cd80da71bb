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

/// The classes whose boxes are fitted when their model file names no refinement, with KITTI's
/// label convention of the class as the prior (docs/detection.md, "Box fit").
inline std::vector<std::string> defaultBoxFitClasses() { return {"Car"}; }

/// The classes whose headings are refined when their model file names no refinement: cars,
/// where it helps; cyclists lose by it (docs/detection.md).  The library's detector refines
/// nothing by default (the paper's bin headings).
inline std::vector<std::string> defaultHeadingRefinementClasses() { return {"Car"}; }

/// The classes whose centres are refined when their model file names no refinement: the small,
/// round classes where it helps (docs/detection.md).
inline std::vector<std::string> defaultCentreRefinementClasses() {
  return {"Pedestrian", "Cyclist"};
}

/// The refinement of `class_name` (case-sensitive, as the label files spell classes): a class of
/// defaultBoxFitClasses() the box fit with its KITTI label convention (kittiLabelConvention) as
/// the size prior, else a class of defaultHeadingRefinementClasses() the heading refinement, else
/// one of defaultCentreRefinementClasses() the centre refinement, else none.
ModelRefinement defaultRefinement(const std::string& class_name);

/// `metadata`'s refinement, or defaultRefinement of its class where the file names none.
ModelRefinement refinementOrDefault(const ModelMetadata& metadata);

/// Gives each class of `detector`'s box fit (getBoxFit) that has no size prior (its model asks
/// for another refinement or none) its KITTI label convention, where the class has one (Car,
/// Pedestrian, Cyclist): the prior an explicit box fit (--refine-box, ~refine_box) of such a
/// model gets in the apps.  The detector itself takes priors from the model files only.
template <typename Detector>
void supplyDefaultBoxFitPriors(Detector& detector) {
  for (const std::string& c : detector.getBoxFit())
    if (!detector.getBoxFitPrior(c))
      if (const auto convention = kittiLabelConvention(c)) detector.setBoxFitPrior(c, *convention);
}

}  // namespace pcl_vote3deep
