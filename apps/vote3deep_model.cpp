// vote3deep_model: shows a model file (class, boxes, orientations, threshold, architecture, a
// line about its provenance; --provenance: the whole history as an indented tree) and writes a copy
// with another detection score threshold or orientation count, the model settings a user tunes
// after training: the threshold e.g. to the best-F1 score on a validation set
// (scripts/calibrate_thresholds.sh), the number of orientation bins the detector runs the network
// at (e.g. fewer than it was trained for, for speed, when heading refinement recovers the
// accuracy), the box its detections report (e.g. KITTI's label convention for the class,
// kitti/kitti_label_convention.h), the refinement after NMS its detections get and the box fit's
// size prior (ModelMetadata::refinement; a class of one's own, a Van or a Truck, or a car model for
// another LiDAR gets the box fit with its own prior).  Each change is recorded in the copy's
// provenance.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app_common.h"
#include "model_directory.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/default_refinement.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

/// "box_fit, size prior 3.88/0.41 x 1.63/0.13 x 1.53/0.13 m (mean/sd, l x w x h)", "centre",
/// "centre, heading principal_axis".
std::string refinementText(const ModelRefinement& r) {
  std::string text = boxRefinementName(r.method);
  if (r.heading) text += std::string(", heading ") + headingMethodName(*r.heading);
  if (r.method != BoxRefinement::kBoxFit) return text;
  const BoxSizePrior& p = r.size_prior;
  char prior[160];
  std::snprintf(prior, sizeof(prior),
                ", size prior %.2f/%.2f x %.2f/%.2f x %.2f/%.2f m (mean/sd, l x w x h)",
                p.length.mean, p.length.sd, p.width.mean, p.width.sd, p.height.mean, p.height.sd);
  return text + prior;
}

/// The model's refinement as the file gives it, or what the apps give a file without one.
std::string fileRefinementText(const ModelMetadata& md) {
  if (md.refinement) return refinementText(*md.refinement);
  return "not in the file (the apps give its class " +
         refinementText(defaultRefinement(md.class_name)) + ")";
}

/// --set-size-prior's text: six positive sizes (mean and sd of length, width, height) or
/// 'kitti', KITTI's label convention of `class_name`.
BoxSizePrior parseSizePrior(const std::string& text, const std::string& class_name) {
  if (text == "kitti") {
    const auto k = kittiLabelConvention(class_name);
    if (!k)
      throw app::UsageError(
          "--set-size-prior kitti: KITTI's label convention covers Car, Pedestrian and "
          "Cyclist, not '" +
          class_name + "'");
    return *k;
  }
  const std::vector<double> v = app::parseRealList("--set-size-prior", text);
  const bool positive = v.size() == 6 && std::all_of(v.begin(), v.end(), [](double x) {
                          return x > 0.0 && x <= kModelBounds.max_box_size;
                        });
  if (!positive)
    throw app::UsageError(
        "--set-size-prior takes six positive sizes in m (LENGTH_MEAN,LENGTH_SD,WIDTH_MEAN,"
        "WIDTH_SD,HEIGHT_MEAN,HEIGHT_SD) or 'kitti', not '" +
        text + "'");
  auto f = [&](std::size_t i) { return static_cast<float>(v[i]); };
  return BoxSizePrior{{f(0), f(1)}, {f(2), f(3)}, {f(4), f(5)}};
}

/// A provenance value that is itself JSON text (an earlier model's provenance, nested by
/// fine-tuning), parsed; other values as they are.
nlohmann::json unnest(const nlohmann::json& v) {
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    if (!s.empty() && (s.front() == '{' || s.front() == '[')) {
      nlohmann::json parsed = nlohmann::json::parse(s, nullptr, false);
      if (!parsed.is_discarded()) return parsed;
    }
  }
  return v;
}

/// A scalar as text: strings without quotes, floats in the shortest "%g"-style spelling.
std::string scalarText(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.7g", v.get<double>());
    return buf;
  }
  return v.dump();
}

/// One line about a provenance (the trainer's JSON): trainer and source version, training
/// frames and positives, best epoch, how many models it was fine-tuned from, and the number of
/// edits with the last one.  Free text: its first line.
std::string provenanceSummary(const std::string& provenance) {
  const nlohmann::json p = nlohmann::json::parse(provenance, nullptr, false);
  if (!p.is_object()) {
    const std::string first = provenance.substr(0, provenance.find('\n'));
    if (first.empty()) return "(none)";
    return first.size() < provenance.size() ? first + " ... (--provenance for all)" : first;
  }
  auto field = [&p](const char* key) {
    return p.contains(key) ? scalarText(unnest(p[key])) : std::string("?");
  };
  std::string text = field("trainer") + " (source " + field("source_version") + "), " +
                     field("training_frames") + " training frames, " + field("positives") +
                     " positives, best epoch " + field("best_epoch") + " of " +
                     field("epochs_done");
  int ancestors = 0;
  for (nlohmann::json q = p; q.is_object() && q.contains("init_model_provenance");
       q = unnest(q["init_model_provenance"]))
    ++ancestors;
  if (ancestors > 0)
    text += ", fine-tuned from a model of " + std::to_string(ancestors) +
            (ancestors == 1 ? " training run" : " training runs");
  const nlohmann::json edits = p.value("edits", nlohmann::json::array());
  if (edits.is_array() && !edits.empty())
    text +=
        "\n  edits: " + std::to_string(edits.size()) + ", the last: " + scalarText(edits.back());
  return text + "\n  (vote3deep_model FILE --provenance: the whole history)";
}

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
  std::printf("  refinement after NMS: %s\n", fileRefinementText(md).c_str());
  if (md.score_search)
    std::printf(
        "  score search: coarse to fine, a lattice of stride %d in x and %d in y first, margin "
        "%g\n",
        md.score_search->stride, md.score_search->stride_y, md.score_search->margin);
  else
    std::printf("  score search: every cell (exact)\n");
  std::printf("  %zu layers, receptive field %dx%dx%d cells, %zu parameters\n",
              m.network->numLayers(), rf.x, rf.y, rf.z, m.network->parameterCount());
  for (std::size_t i = 0; i < m.network->numLayers(); ++i) {
    const auto& l = m.network->layer(i);
    std::printf("    layer %zu: %dx%dx%d, %d -> %d maps%s\n", i + 1, l.kernel().x, l.kernel().y,
                l.kernel().z, l.inChannels(), l.outChannels(), l.relu() ? ", ReLU" : "");
  }
  std::printf("  provenance: %s\n", provenanceSummary(md.provenance).c_str());
}

/// One line per value of `v` at `indent`: "key: value", or "key:" above its members indented
/// two more; list items as "- ".  Nested provenance texts are unnested first.
void printTree(const nlohmann::json& raw, int indent) {
  const nlohmann::json v = unnest(raw);
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      const nlohmann::json child = unnest(it.value());
      if (child.is_structured() && !child.empty()) {
        std::printf("%s%s:\n", pad.c_str(), it.key().c_str());
        printTree(child, indent + 2);
      } else {
        std::printf("%s%s: %s\n", pad.c_str(), it.key().c_str(),
                    child.is_structured() ? child.dump().c_str() : scalarText(child).c_str());
      }
    }
  } else if (v.is_array()) {
    for (const nlohmann::json& raw_item : v) {
      const nlohmann::json item = unnest(raw_item);
      if (item.is_structured() && !item.empty()) {
        std::printf("%s-\n", pad.c_str());
        printTree(item, indent + 2);
      } else {
        std::printf("%s- %s\n", pad.c_str(),
                    item.is_structured() ? item.dump().c_str() : scalarText(item).c_str());
      }
    }
  } else {
    std::printf("%s%s\n", pad.c_str(), scalarText(v).c_str());
  }
}

int run(int argc, char** argv) {
  std::string file, out, threshold, bins_text, box_text, refinement_text, prior_text, heading_text,
      search_text, note;
  bool show_provenance = false;
  po::options_description desc(
      "vote3deep_model: show a model file, or write a copy with another score threshold,\n"
      "orientation count, reported box or refinement\n"
      "usage: vote3deep_model FILE [--set-threshold T] [--set-bins N] [--set-box L,W,H|kitti] "
      "[--set-refinement none|heading|centre|box_fit [--set-size-prior "
      "LM,LSD,WM,WSD,HM,HSD|kitti]] [--set-heading bin|closeness|principal_axis] "
      "[--set-score-search STRIDE,MARGIN[,STRIDE_Y]] -o FILE2 "
      "[--note TEXT]]\n"
      "       vote3deep_model FILE --provenance\n"
      "Options");
  desc.add_options()("help,h", "show this help")(
      "input", po::value(&file),
      "FILE (positional): the model file (.v3dmodel), or a vote3deep_train run folder (its best "
      "model)")("set-threshold", po::value(&threshold), "detection score threshold of the copy")(
      "set-bins", po::value(&bins_text),
      "orientation bins (over the model's span) the detector runs the copy at")(
      "set-box", po::value(&box_text),
      "the box (length,width,height in m) the copy's detections report, or 'kitti': the mean "
      "KITTI label of the model's class (Car 3.88 x 1.63 x 1.53, Pedestrian 0.84 x 0.66 x "
      "1.76, Cyclist 1.76 x 0.60 x 1.74)")(
      "set-refinement", po::value(&refinement_text),
      "the refinement after NMS the copy's detections get: none, heading, centre or box_fit "
      "(docs/detection.md: refinements in the model file)")(
      "set-size-prior", po::value(&prior_text),
      "the box fit's size prior: mean and sd of length, width and height in m "
      "(LM,LSD,WM,WSD,HM,HSD), or 'kitti': KITTI's label convention of the model's class "
      "(default with --set-refinement box_fit: the model's prior, else 'kitti')")(
      "set-heading", po::value(&heading_text),
      "where the copy's detections get their heading after NMS: bin (their orientation bin's), "
      "closeness (the L-shape search within half a bin: the heading refinement's, the box "
      "fit's) or principal_axis (the axis of the points where they are elongated, anywhere in "
      "the span: for cyclists); default with --set-refinement: the method's own "
      "(docs/detection.md: principal-axis heading)")(
      "set-score-search", po::value(&search_text),
      "STRIDE,MARGIN[,STRIDE_Y]: how the detector searches the copy's score layer -- coarse to "
      "fine, every STRIDE-th column in x (and STRIDE_Y-th in y) first, then around the cells "
      "above the threshold - MARGIN there; 1,0: every cell, exact (docs/detection.md: score "
      "search)")("output,o", po::value(&out), "where to write the copy (may be FILE itself)")(
      "note", po::value(&note), "why, recorded in the copy's provenance")(
      "provenance", po::bool_switch(&show_provenance),
      "print the model's whole history (training runs, options, edits, the models it was "
      "fine-tuned from) as an indented tree");
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (!app::parseCommandLine(
          argc, argv, desc, pos, vm,
          {{"--file", "", "FILE as an argument"}, {"--out", "--output", "-o/--output"}}))
    return app::kExitSuccess;
  if (file.empty()) throw app::UsageError("no model FILE given");
  const bool edit_any = !threshold.empty() || !bins_text.empty() || !box_text.empty() ||
                        !refinement_text.empty() || !prior_text.empty() || !heading_text.empty() ||
                        !search_text.empty();
  if (edit_any != !out.empty())
    throw app::UsageError(
        "-o/--output goes with --set-threshold, --set-bins, --set-box, --set-refinement, "
        "--set-size-prior, --set-heading or --set-score-search, and they with it");
  file = app::bestModelOfRunFolder(file);  // a vote3deep_train run folder: its best model
  Model m;
  {
    app::InputScope scope(file);
    m = loadModel(file);
  }
  if (show_provenance) {
    if (edit_any) throw app::UsageError("--provenance only shows: it takes no --set-* or -o");
    std::printf("%s: provenance\n", file.c_str());
    const nlohmann::json p = nlohmann::json::parse(m.metadata.provenance, nullptr, false);
    if (p.is_discarded())
      std::printf("  %s\n", m.metadata.provenance.c_str());
    else
      printTree(p, 2);
    return app::kExitSuccess;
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
  if (!search_text.empty()) {
    ScoreSearch now;
    try {
      now = parseScoreSearch(search_text);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(std::string("--set-score-search ") + e.what());
    }
    const ScoreSearch was = m.metadata.score_search.value_or(ScoreSearch());
    char text[160];
    std::snprintf(text, sizeof(text), "score_search %d,%g,%d -> %d,%g,%d", was.stride, was.margin,
                  was.stride_y, now.stride, now.margin, now.stride_y);
    edits.push_back(text + why);
    if (now.stride == 1 && now.stride_y == 1)
      m.metadata.score_search.reset();  // exact: the default
    else
      m.metadata.score_search = now;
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
  if (!refinement_text.empty() || !prior_text.empty() || !heading_text.empty()) {
    const std::optional<ModelRefinement>& was = m.metadata.refinement;
    ModelRefinement r = was.value_or(ModelRefinement());
    if (!refinement_text.empty()) {
      try {
        r.method = parseBoxRefinement(refinement_text, "--set-refinement");
      } catch (const std::invalid_argument& e) {
        throw app::UsageError(e.what());
      }
      r.heading.reset();  // a new method brings its own heading unless --set-heading says
    }
    if (!heading_text.empty()) {
      try {
        r.heading = parseHeadingMethod(heading_text, "--set-heading");
      } catch (const std::invalid_argument& e) {
        throw app::UsageError(e.what());
      }
      const std::string contradiction = headingContradiction(r);
      if (!contradiction.empty()) throw app::UsageError("--set-heading: " + contradiction);
    }
    if (r.method != BoxRefinement::kBoxFit) {
      if (!prior_text.empty())
        throw app::UsageError(
            "--set-size-prior is the box fit's: it goes with --set-refinement "
            "box_fit (or a model whose refinement is box_fit)");
      r.size_prior = BoxSizePrior();
    } else if (!prior_text.empty() || !was || was->method != BoxRefinement::kBoxFit) {
      r.size_prior =
          parseSizePrior(prior_text.empty() ? "kitti" : prior_text, m.metadata.class_name);
    }
    edits.push_back("refinement " +
                    (was ? refinementText(*was) : std::string("(none in the file)")) + " -> " +
                    refinementText(r) + why);
    m.metadata.refinement = r;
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
