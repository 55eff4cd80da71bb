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

#include "pcl_vote3deep/engine/model_file.h"

namespace pcl_vote3deep {

/// The refinement of `class_name` (case-sensitive, as the label files spell classes): a class of
/// defaultBoxFitClasses() the box fit with its KITTI label convention (kittiLabelConvention) as
/// the size prior, else a class of defaultHeadingRefinementClasses() the heading refinement, else
/// one of defaultCentreRefinementClasses() the centre refinement, else none.
ModelRefinement defaultRefinement(const std::string& class_name);

/// `metadata`'s refinement, or defaultRefinement of its class where the file names none.
ModelRefinement refinementOrDefault(const ModelMetadata& metadata);

}  // namespace pcl_vote3deep
