// Trainer: checkpoints of a run and resuming from one (the run folder's checkpoint.bin and
// run.json).
//
// checkpoint.bin (little-endian): magic "V3DTRAIN", uint32 version 1, the JSON header (uint64
// length + text: run options and data sets, epoch, optimizer steps, best AP and epoch, the
// epoch history), the network's parameters and the optimizer's velocity (uint64 count +
// floats), the mined negatives (uint64 count + examples without points), CRC-32 of all before.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "example_encoding.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/training/trainer.h"
#include "run_folder.h"
#include "trainer_json.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr char kCheckpointMagic[8] = {'V', '3', 'D', 'T', 'R', 'A', 'I', 'N'};
constexpr std::uint32_t kCheckpointVersion = 1;

std::vector<std::uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrainingDataError(path + ": cannot read");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>());
}

}  // namespace

std::string Trainer::optionsJson() const {
  json v = json::array();
  for (const TrainingSet& s : validation_) v.push_back(trainingSetJson(s));
  return json{{"options", options_}, {"training", trainingSetJson(training_)}, {"validation", v}}
      .dump(2);
}

void Trainer::writeCheckpoint() const {
  ByteWriter w;
  w.putBytes(kCheckpointMagic, sizeof kCheckpointMagic);
  w.put<std::uint32_t>(kCheckpointVersion);
  const json head{{"run", json::parse(optionsJson())}, {"epoch", epoch_},
                  {"steps", optimizer_->steps()},      {"best_ap", best_ap_},
                  {"best_epoch", best_epoch_},         {"history", history_}};
  w.putString(head.dump());
  w.putFloats(net_->flatParameters());
  w.putFloats(optimizer_->velocity());
  std::vector<const TrainingExample*> mined;
  for (const auto& e : examples_)
    if (e.source == ExampleSource::kMinedNegative) mined.push_back(&e);
  w.put<std::uint64_t>(mined.size());
  for (const TrainingExample* e : mined) putExample(w, *e, false);
  w.put<std::uint32_t>(crc32(w.bytes().data(), w.bytes().size()));
  writeWholeFileAtomic((fs::path(run_dir_) / kCheckpointFile).string(),
                       std::string(w.bytes().begin(), w.bytes().end()));
}

std::unique_ptr<Trainer> Trainer::resume(const std::string& run_dir, Communicator::Ptr comm,
                                         const std::vector<TrainingSet>* validation_override) {
  const std::string path = (fs::path(run_dir) / kCheckpointFile).string();
  if (!fs::is_regular_file(path)) throw TrainingDataError(path + ": no checkpoint to resume from");
  const std::vector<std::uint8_t> bytes = readFile(path);
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kCheckpointMagic, 8) != 0)
    throw TrainingDataError(path + ": not a vote3deep training checkpoint");
  const auto stored_crc =
      ByteReader<TrainingDataError>(bytes, bytes.size() - 4, path).get<std::uint32_t>();
  if (crc32(bytes.data(), bytes.size() - 4) != stored_crc)
    throw TrainingDataError(path + ": checksum mismatch (damaged checkpoint)");
  ByteReader<TrainingDataError> r(bytes, 8, path);
  if (r.get<std::uint32_t>() != kCheckpointVersion)
    throw TrainingDataError(path + ": unknown checkpoint version");
  json head;
  try {
    head = json::parse(r.getString());
  } catch (const std::exception& e) {
    throw TrainingDataError(path + ": bad header: " + e.what());
  }
  std::unique_ptr<Trainer> t(new Trainer());
  t->run_dir_ = run_dir;
  t->comm_ = comm ? comm : std::make_shared<SingleProcessCommunicator>();
  const json& run = head.at("run");
  t->options_ = run.at("options").get<TrainerOptions>();
  t->training_ = loadTrainingSet(run.at("training"), t->options_.class_name, "training");
  if (validation_override) {
    t->validation_ = *validation_override;
  } else {
    for (const auto& v : run.at("validation"))
      t->validation_.push_back(loadTrainingSet(v, t->options_.class_name, "validation"));
  }
  if (t->options_.init_model.empty()) {
    t->prepare();
  } else {
    const Model init = loadModel((fs::path(run_dir) / kInitModelFile).string());
    t->prepare(&init);
  }
  t->net_->setFlatParameters(r.getFloats());
  const std::vector<float> velocity = r.getFloats();
  t->optimizer_->setState(velocity, head.at("steps").get<std::uint64_t>());
  t->epoch_ = head.at("epoch");
  t->best_ap_ = head.at("best_ap");
  t->best_epoch_ = head.at("best_epoch");
  t->history_ = head.at("history").get<std::vector<EpochRecord>>();
  // Mined negatives: re-cut from their frames.
  const auto n_mined = r.get<std::uint64_t>();
  std::vector<TrainingExample> mined;
  for (std::uint64_t i = 0; i < n_mined; ++i) mined.push_back(getExample(r, false));
  int loaded = -1;
  pcl::PointCloud<pcl::PointXYZI>::Ptr view;
  std::vector<std::size_t> idx(mined.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return mined[a].frame < mined[b].frame; });
  std::vector<TrainingExample> recut(mined.size());
  for (std::size_t i : idx) {
    const TrainingExample& m = mined[i];
    if (m.frame < 0 || m.frame >= static_cast<int>(t->training_.frames().size()))
      throw TrainingDataError(path + ": mined negative of an unknown frame");
    if (m.frame != loaded) {
      const TrainingFrame& f = t->training_.frames()[static_cast<std::size_t>(m.frame)];
      pcl::PointCloud<pcl::PointXYZI> cloud;
      loadPointCloud(f.cloud_path, cloud);
      view = cameraViewCloud(cloud, f.calibration);
      loaded = m.frame;
    }
    TrainingExample e =
        t->extractor_->cut(*view, m.centre, m.heading, -1, ExampleSource::kMinedNegative, m.frame);
    e.score = m.score;
    recut[i] = std::move(e);
  }
  for (auto& e : recut) t->examples_.push_back(std::move(e));
  return t;
}

}  // namespace pcl_vote3deep
