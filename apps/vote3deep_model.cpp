// vote3deep_model: shows a model file (class, boxes, orientations, threshold, architecture,
// provenance) and writes a copy with another detection score threshold or orientation count, the
// model settings a user tunes after training: the threshold e.g. to the best-F1 score on a
// validation set (scripts/calibrate_thresholds.sh), the number of orientation bins the detector
// runs the network at (e.g. fewer than it was trained for, for speed, when heading refinement
// recovers the accuracy), the box its detections report (e.g. KITTI's label convention for the
// class, io/kitti_label_convention.h).  Each change is recorded in the copy's provenance.
#include <boost/program_options.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/io/kitti_label_convention.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

void print(const std::string& path, const Model& m) {
  const ModelMetadata& md = m.metadata;
  const KernelSize rf = m.network->receptiveField();
  std::printf("%s\n  class %s, cell %.2f m, %d orientation bins over %.0f deg\n", path.c_str(),
              md.class_name.c_str(), md.cell_size, md.orientation_bins,
              md.orientation_span * 180.0 / kPi);
  std::printf("  fixed box %.2f x %.2f x %.2f m, reported box %.2f x %.2f x %.2f m\n",
              md.box.length, md.box.width, md.box.height, md.detectionBox().length,
              md.detectionBox().width, md.detectionBox().height);
  std::printf("  score threshold %.4g, NMS overlap %.2f, features %s\n", md.score_threshold,
              md.nms_overlap, md.features.c_str());
  std::printf("  %zu layers, receptive field %dx%dx%d cells, %zu parameters\n",
              m.network->numLayers(), rf.x, rf.y, rf.z, m.network->parameterCount());
  for (std::size_t i = 0; i < m.network->numLayers(); ++i) {
    const auto& l = m.network->layer(i);
    std::printf("    layer %zu: %dx%dx%d, %d -> %d maps%s\n", i + 1, l.kernel().x, l.kernel().y,
                l.kernel().z, l.inChannels(), l.outChannels(), l.relu() ? ", ReLU" : "");
  }
  std::printf("  provenance: %s\n", md.provenance.c_str());
}

int run(int argc, char** argv) {
  std::string file, out, threshold, bins_text, box_text, note;
  po::options_description desc(
      "vote3deep_model: show a model file, or write a copy with another score threshold,\n"
      "orientation count or reported box\n"
      "usage: vote3deep_model FILE [--set-threshold T] [--set-bins N] [--set-box L,W,H|kitti] "
      "-o FILE2 [--note TEXT]]\n"
      "Options");
  desc.add_options()("help,h", "show this help")("input", po::value(&file),
                                                 "FILE (positional): the model file (.v3dmodel)")(
      "set-threshold", po::value(&threshold), "detection score threshold of the copy")(
      "set-bins", po::value(&bins_text),
      "orientation bins (over the model's span) the detector runs the copy at")(
      "set-box", po::value(&box_text),
      "the box (length,width,height in m) the copy's detections report, or 'kitti': the mean "
      "KITTI label of the model's class (Car 3.88 x 1.63 x 1.53, Pedestrian 0.84 x 0.66 x "
      "1.76, Cyclist 1.76 x 0.60 x 1.74)")(
      "output,o", po::value(&out), "where to write the copy (may be FILE itself)")(
      "note", po::value(&note), "why, recorded in the copy's provenance");
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (!app::parseCommandLine(
          argc, argv, desc, pos, vm,
          {{"--file", "", "FILE as an argument"}, {"--out", "--output", "-o/--output"}}))
    return app::kExitSuccess;
  if (file.empty()) throw app::UsageError("no model FILE given");
  const bool edit_any = !threshold.empty() || !bins_text.empty() || !box_text.empty();
  if (edit_any != !out.empty())
    throw app::UsageError(
        "-o/--output goes with --set-threshold, --set-bins or --set-box, and they with it");
  Model m;
  {
    app::InputScope scope(file);
    m = loadModel(file);
  }
  if (!edit_any) {
    print(file, m);
    return app::kExitSuccess;
  }
  std::vector<std::string> edits;
  const std::string why = note.empty() ? "" : ": " + note;
  if (!threshold.empty()) {
    const float t = static_cast<float>(app::parseReal("--set-threshold", threshold, -1e6, 1e6));
    edits.push_back("score_threshold " + std::to_string(m.metadata.score_threshold) + " -> " +
                    std::to_string(t) + why);
    m.metadata.score_threshold = t;
  }
  if (!bins_text.empty()) {
    const int n = app::parseInteger<int>("--set-bins", bins_text, 1, 360);
    edits.push_back("orientation_bins " + std::to_string(m.metadata.orientation_bins) + " -> " +
                    std::to_string(n) + why);
    m.metadata.orientation_bins = n;
  }
  if (!box_text.empty()) {
    ObjectBox b;
    if (box_text == "kitti") {
      const auto k = kittiLabelConvention(m.metadata.class_name);
      if (!k)
        throw app::UsageError(
            "--set-box kitti: KITTI's label convention covers Car, Pedestrian "
            "and Cyclist, not '" +
            m.metadata.class_name + "'");
      b = ObjectBox{k->length.mean, k->width.mean, k->height.mean};
    } else {
      const std::vector<double> v = app::parseRealList("--set-box", box_text);
      if (v.size() != 3 || !(v[0] > 0.0 && v[1] > 0.0 && v[2] > 0.0))
        throw app::UsageError("--set-box takes three positive sizes L,W,H or 'kitti', not '" +
                              box_text + "'");
      b = ObjectBox{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
    }
    const ObjectBox& was = m.metadata.detectionBox();
    char text[160];
    std::snprintf(text, sizeof(text), "output_box %.2f x %.2f x %.2f -> %.2f x %.2f x %.2f",
                  was.length, was.width, was.height, b.length, b.width, b.height);
    edits.push_back(text + why);
    m.metadata.output_box = b;
  }
  // Provenance is the trainer's JSON object; the edits are appended to its "edits" list
  // (free-text provenance gets them as lines).
  nlohmann::json p = nlohmann::json::parse(m.metadata.provenance, nullptr, false);
  for (const std::string& e : edits) {
    if (p.is_object())
      p["edits"].push_back(e);
    else
      m.metadata.provenance += (m.metadata.provenance.empty() ? "" : "\n") + e;
  }
  if (p.is_object()) m.metadata.provenance = p.dump();
  saveModel(out, *m.network, m.metadata);
  for (const std::string& e : edits) std::printf("wrote %s (%s)\n", out.c_str(), e.c_str());
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_model", argc, argv, run); }
