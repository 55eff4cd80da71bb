// The files of a training run folder that more than one part of the trainer names.
#pragma once

namespace pcl_vote3deep {

/// The run's options and data sets (JSON), rewritten when a run is extended.
constexpr const char* kRunFile = "run.json";
/// Everything resume() needs: weights, optimizer state, history, mined negatives.
constexpr const char* kCheckpointFile = "checkpoint.bin";
/// The run folder's copy of TrainerOptions::init_model (resume() reads it).
constexpr const char* kInitModelFile = "init.v3dmodel";
/// The model of the best validation (a run folder given as a model names it: `--init RUN`).
constexpr const char* kBestModelFile = "best.v3dmodel";

}  // namespace pcl_vote3deep
