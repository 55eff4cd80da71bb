// kSimulatorRevision: the revision of what the simulator produces for given settings (seed,
// config, calibration).  vote3deep_simulate records it in every output folder's manifest, so that
// resuming a folder written by a simulator that made other frames for the same settings is
// refused (it would silently mix two simulators' frames) unless --overwrite regenerates it.
//
// Bump it with every change that alters generated scenes, returns or labels.
// SimulatorRevision.FingerprintOfTheDefaultScenes (test/simulation/test_sim_dataset.cpp) pins
// the default scenes of seed 1 to this revision: it fails when they change and the revision
// (and the pinned fingerprint) do not.
#pragma once

namespace pcl_vote3deep {

/// What each revision added (docs/simulation.md, "Simulator revisions", has the commits and what
/// each changed in the figures):
/// 1: the sim-to-real defaults with dark car paint.
/// 2: street furniture -- traffic-light posts, multi-plate signs, cabinets, delineators.
/// 3: headings -- angled parking bays (45 and 60 degrees), turning and lane-changing traffic,
///    cars pulling in or out at the curb or askew in parking lanes, bends that turn the
///    vehicles along the road.
/// 4: car cabins -- windows return a weak echo near the sensor and almost none far away and pass
///    little light to the seats behind them: far cars lose their cabin returns as real ones do.
/// 5: labels drawn as KITTI's annotators draw them (label_annotation.h): pedestrians boxed
///    around arms and stride, cyclists' width around bicycle and rider; scenes and returns are
///    those of revision 4.
/// 6: far and faint objects labelled as KITTI's annotators label them: a 2D box down to 10 px
///    and a single return make a label (were 25 px and 5 returns, DontCare below), so cars out
///    to 80 m are labelled cars, as in the real labels; scenes and returns are revision 5's.
constexpr int kSimulatorRevision = 6;

}  // namespace pcl_vote3deep
