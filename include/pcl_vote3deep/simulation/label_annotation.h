// Label annotation: the box KITTI's annotators would have drawn around a simulated object,
// given the tight box of its mesh (SceneObject::labelBox).  Cars, vans, trucks, sitting people
// and misc objects are boxed tight to the body, as KITTI boxes them.  A pedestrian's length and
// width and a cyclist's width are drawn the annotators' way (kitti/kitti_label_convention.h):
// around arms and stride, never smaller than the body itself, so that the simulator's labels
// have the real labels' sizes (a tight box makes a walking person 0.3-0.7 m long where KITTI's
// labels average 0.84 m).  The centre, bottom and heading stay those of the tight box.
#pragma once

#include <cstdint>

#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/simulation/scene_object.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

/// The annotated box of an object of class c whose mesh has the tight box `tight`, drawing from
/// rng (nothing is drawn for the tight-boxed classes).
OrientedBox annotatedLabelBox(const OrientedBox& tight, ObjectClass c, SimRandom& rng);

/// The generator annotatedLabelBox draws from for object `index` of a frame whose labels are
/// seeded with `seed`: a stream of its own, so that labels never change the scene or the scan.
SimRandom annotationRandom(std::uint64_t seed, std::uint64_t index);

}  // namespace pcl_vote3deep
