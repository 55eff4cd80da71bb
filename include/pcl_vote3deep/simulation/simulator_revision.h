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

/// 1: issue 11's defaults (dark paint, furniture-less clutter), up to 47a9858.
/// 2: street furniture -- traffic-light posts, multi-plate signs, cabinets, delineators (c0ae4d7).
/// 3: headings -- angled parking bays (45 and 60 degrees), turning and lane-changing traffic,
///    cars pulling in or out at the curb or askew in parking lanes, bends that turn the
///    vehicles along the road (1bde822).
constexpr int kSimulatorRevision = 3;

}  // namespace pcl_vote3deep
