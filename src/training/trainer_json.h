// The JSON form of the trainer's records (run.json, the checkpoint header, model provenance):
// one description per struct, read and written from it.  Key names are the files' own, so runs
// and checkpoints written before still load; keys added later have an explicit value for files
// that lack them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "pcl_vote3deep/training/detection_validation.h"
#include "pcl_vote3deep/training/trainer.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ValidationResult, valid, ap_image, ap_bev, ap_3d, ap40_image,
                                   ap40_3d, n_gt, n_detections, recall, precision, ap_image_loose,
                                   ap_3d_loose)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EpochRecord, epoch, loss, hinge, l1, accuracy, examples,
                                   positives, negatives, mined, examples_per_s, seconds, sparsity,
                                   validation, mined_added, hnm_seconds, validation_seconds)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DataFolder, path, weight)

/// TrainerOptions' keys: field(key, member) for the keys every run.json has, field(key, member,
/// absent) for those added later (`absent`: the value an older file meant).
template <typename Fields>
void describeTrainerOptions(TrainerOptions& o, Fields&& field) {
  field("class_name", o.class_name);
  field("model", o.model);
  field("hidden_filters", o.hidden_filters);
  field("l1_lambda", o.l1_lambda);
  field("epochs", o.epochs);
  field("batch_size", o.batch_size);
  field("learning_rate", o.sgd.learning_rate);
  field("momentum", o.sgd.momentum);
  field("weight_decay", o.sgd.weight_decay);
  field("seed", o.seed);
  field("threads", o.threads);
  field("hnm_every", o.hnm_every);
  field("positive_fraction", o.positive_fraction, 0.0f);  // older runs: off
  field("hnm_per_frame", o.hnm.per_frame);
  field("hnm_threshold", o.hnm.score_threshold);
  field("hnm_max_overlap", o.hnm.max_overlap);
  field("val_every", o.val_every);
  field("val_threshold", o.validation.score_threshold);
  field("val_max_detections", o.validation.max_detections);
  field("orientations", o.orientations);
  field("cell_size", o.cell_size);
  field("min_points", o.min_points);
  field("percentile", o.percentile);
  field("output_percentile", o.output_percentile, 0.0f);  // older runs reported the class box
  field("command_line", o.command_line, std::string());
  field("init_model", o.init_model, std::string());  // older runs: He initialisation
  field("output_box_from_labels", o.output_box_from_labels, false);  // older: the init's box
}

void to_json(nlohmann::json& j, const TrainerOptions& o);
void from_json(const nlohmann::json& j, TrainerOptions& o);

/// A training set as run.json records it (its folders and, if restricted, its frame ids) ...
nlohmann::json trainingSetJson(const TrainingSet& s);
/// ... and loaded again from that record.
TrainingSet loadTrainingSet(const nlohmann::json& j, const std::string& class_name,
                            const std::string& what);

}  // namespace pcl_vote3deep
