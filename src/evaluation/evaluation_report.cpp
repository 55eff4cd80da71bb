// Tables, JSON and PR curves of an evaluation (see evaluation_report.h).
#include "pcl_vote3deep/evaluation/evaluation_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/render/pr_curve_plot.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;

namespace {

/// Whether an AP means anything: the class has ground truth counted at this difficulty (an AP
/// of detections without any is 0 by the benchmark's arithmetic, not a measurement) and the
/// result is valid (KittiApResult::valid).  Tables print "n/a", JSON null, otherwise.
bool apDefined(const KittiApResult& r) { return r.valid && r.n_gt > 0; }

}  // namespace

std::string formatKittiResultTable(const KittiEvaluationResult& result, KittiMetric metric,
                                   bool recall_sampled) {
  std::ostringstream out;
  if (!result.hasMetric(metric)) return out.str();
  out << kittiMetricTitle(metric) << " [" << kittiMetricKey(metric) << "], "
      << (metric == KittiMetric::kAos ? "AOS" : "AP") << " in %, " << result.num_frames << " frames"
      << (recall_sampled ? ", sampled at actual recall levels" : "") << "\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%-11s | %-26s | %-26s | %s\n", "", "11-point interpolation",
                "40-point interpolation", "ground truth counted");
  out << buf;
  std::snprintf(buf, sizeof(buf), "%-11s | %8s %8s %8s | %8s %8s %8s | %5s %5s %5s\n", "class",
                "easy", "moderate", "hard", "easy", "moderate", "hard", "easy", "mod", "hard");
  out << buf;
  out << std::string(std::string(buf).size() - 1, '-') << "\n";
  for (KittiClass cls : kKittiClasses) {
    std::string cells[2][3];
    int n_gt[3];
    for (KittiDifficulty d : kKittiDifficulties) {
      const KittiApResult& r = result.get(metric, cls, d);
      const int k = static_cast<int>(d);
      n_gt[k] = r.n_gt;
      for (int interp = 0; interp < 2; ++interp) {
        if (!apDefined(r)) {
          cells[interp][k] = "n/a";
        } else {
          char v[32];
          const double ap = recall_sampled ? (interp == 0 ? r.ap_11_recall : r.ap_40_recall)
                                           : (interp == 0 ? r.ap_11 : r.ap_40);
          std::snprintf(v, sizeof(v), "%.2f", ap);
          cells[interp][k] = v;
        }
      }
    }
    std::snprintf(buf, sizeof(buf), "%-11s | %8s %8s %8s | %8s %8s %8s | %5d %5d %5d\n",
                  kittiClassName(cls).c_str(), cells[0][0].c_str(), cells[0][1].c_str(),
                  cells[0][2].c_str(), cells[1][0].c_str(), cells[1][1].c_str(),
                  cells[1][2].c_str(), n_gt[0], n_gt[1], n_gt[2]);
    out << buf;
  }
  return out.str();
}

std::string formatKittiPrecisionAtRecallTable(const KittiEvaluationResult& result,
                                              KittiMetric metric) {
  std::ostringstream out;
  if (!result.hasMetric(metric)) return out.str();
  out << kittiMetricTitle(metric) << " [" << kittiMetricKey(metric) << "], "
      << (metric == KittiMetric::kAos ? "orientation similarity" : "precision")
      << " in % at 50 % and 80 % recall (the best threshold reaching it; 0: never reached), "
      << result.num_frames << " frames\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%-11s | %-17s | %-17s | %-17s\n", "", "easy", "moderate",
                "hard");
  out << buf;
  std::snprintf(buf, sizeof(buf), "%-11s | %8s %8s | %8s %8s | %8s %8s\n", "class", "R50", "R80",
                "R50", "R80", "R50", "R80");
  out << buf << std::string(std::string(buf).size() - 1, '-') << "\n";
  for (KittiClass cls : kKittiClasses) {
    std::string cells[6];
    for (KittiDifficulty d : kKittiDifficulties) {
      const KittiApResult& r = result.get(metric, cls, d);
      const int k = static_cast<int>(d);
      char v[32] = "-";
      if (r.valid && r.n_gt > 0) std::snprintf(v, sizeof(v), "%.2f", r.precision_at_recall_50);
      cells[2 * k] = v;
      if (r.valid && r.n_gt > 0) std::snprintf(v, sizeof(v), "%.2f", r.precision_at_recall_80);
      cells[2 * k + 1] = v;
    }
    std::snprintf(buf, sizeof(buf), "%-11s | %8s %8s | %8s %8s | %8s %8s\n",
                  kittiClassName(cls).c_str(), cells[0].c_str(), cells[1].c_str(), cells[2].c_str(),
                  cells[3].c_str(), cells[4].c_str(), cells[5].c_str());
    out << buf;
  }
  return out.str();
}

std::string formatKittiIntervalTable(const KittiEvaluationResult& result, KittiMetric metric,
                                     bool recall_sampled) {
  std::ostringstream out;
  if (!result.hasMetric(metric)) return out.str();
  const KittiApResult& first = result.get(metric, KittiClass::kCar, KittiDifficulty::kEasy);
  if (first.bootstrap.resamples == 0) return out.str();
  out << kittiMetricTitle(metric) << " [" << kittiMetricKey(metric) << "], 11-point "
      << (metric == KittiMetric::kAos ? "AOS" : "AP")
      << (recall_sampled ? " at actual recall levels" : "") << " and its "
      << 100.0 * first.bootstrap.confidence << " % bootstrap interval over frames ("
      << first.bootstrap.resamples << " resamples of " << result.num_frames << " frames)\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%-11s | %-22s | %-22s | %-22s\n", "class", "easy", "moderate",
                "hard");
  out << buf << std::string(std::string(buf).size() - 1, '-') << "\n";
  for (KittiClass cls : kKittiClasses) {
    std::string cells[3];
    for (KittiDifficulty d : kKittiDifficulties) {
      const KittiApResult& r = result.get(metric, cls, d);
      const KittiApInterval& i = recall_sampled ? r.bootstrap.ap_11_recall : r.bootstrap.ap_11;
      char v[64] = "-";
      if (r.valid && r.bootstrap.valid > 0)
        std::snprintf(v, sizeof(v), "%.2f [%.2f, %.2f]", recall_sampled ? r.ap_11_recall : r.ap_11,
                      i.lower, i.upper);
      cells[static_cast<int>(d)] = v;
    }
    std::snprintf(buf, sizeof(buf), "%-11s | %-22s | %-22s | %-22s\n", kittiClassName(cls).c_str(),
                  cells[0].c_str(), cells[1].c_str(), cells[2].c_str());
    out << buf;
  }
  return out.str();
}

namespace {

nlohmann::json bootstrapJson(const KittiApBootstrap& b) {
  nlohmann::json jb = {
      {"resamples", b.resamples}, {"valid", b.valid}, {"confidence", b.confidence}};
  const std::pair<const char*, const KittiApInterval*> keys[] = {{"AP_11", &b.ap_11},
                                                                 {"AP_40", &b.ap_40},
                                                                 {"AP_11_recall", &b.ap_11_recall},
                                                                 {"AP_40_recall", &b.ap_40_recall}};
  for (const auto& [key, interval] : keys) {
    jb[key] =
        b.valid > 0 ? nlohmann::json({interval->lower, interval->upper}) : nlohmann::json(nullptr);
    jb[std::string(key) + "_std"] =
        b.valid > 0 ? nlohmann::json(interval->std_error) : nlohmann::json(nullptr);
  }
  return jb;
}

nlohmann::json apJson(const KittiApResult& r) {
  auto v = [&r](double x) { return apDefined(r) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"AP_11", v(r.ap_11)},
          {"AP_40", v(r.ap_40)},
          {"AP_11_recall", v(r.ap_11_recall)},
          {"AP_40_recall", v(r.ap_40_recall)},
          {"P_at_R50", v(r.precision_at_recall_50)},
          {"P_at_R80", v(r.precision_at_recall_80)},
          {"n_gt", r.n_gt}};
}

}  // namespace

std::string formatKittiComparisonTable(const std::vector<KittiComparisonEntry>& entries,
                                       bool recall_sampled) {
  std::ostringstream out;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const KittiComparisonEntry& e = entries[k];
    const bool new_metric = k == 0 || entries[k - 1].metric != e.metric;
    const bool new_class = new_metric || entries[k - 1].cls != e.cls;
    if (new_class && k > 0) out << "\n";
    if (new_metric) out << kittiMetricTitle(e.metric) << " [" << kittiMetricKey(e.metric) << "]\n";
    if (new_class) out << "  " << kittiClassName(e.cls) << ":";
    const KittiApComparison& c = e.comparison;
    const double d = recall_sampled ? c.a.ap_11_recall - c.b.ap_11_recall : c.a.ap_11 - c.b.ap_11;
    const KittiApInterval& i = recall_sampled ? c.difference.ap_11_recall : c.difference.ap_11;
    char v[160];
    if (c.difference.valid == 0)
      std::snprintf(v, sizeof(v), "  %s -", kittiDifficultyKey(e.difficulty).c_str());
    else
      std::snprintf(v, sizeof(v), "  %s %+.2f [%+.2f, %+.2f] (led %.0f %% / %.0f %%)",
                    kittiDifficultyKey(e.difficulty).c_str(), d, i.lower, i.upper,
                    100.0 * c.share_a_better, 100.0 * c.share_b_better);
    out << v;
  }
  if (!entries.empty()) out << "\n";
  return out.str();
}

std::string kittiComparisonToJson(const std::vector<KittiComparisonEntry>& entries, int indent) {
  nlohmann::json root = nlohmann::json::object();
  for (const KittiComparisonEntry& e : entries) {
    const KittiApComparison& c = e.comparison;
    const bool valid = c.difference.valid > 0;
    root[kittiMetricKey(e.metric)][kittiClassKey(e.cls)][kittiDifficultyKey(e.difficulty)] = {
        {"a", apJson(c.a)},
        {"b", apJson(c.b)},
        {"difference", bootstrapJson(c.difference)},
        {"share_a_better", valid ? nlohmann::json(c.share_a_better) : nlohmann::json(nullptr)},
        {"share_b_better", valid ? nlohmann::json(c.share_b_better) : nlohmann::json(nullptr)}};
  }
  return root.dump(indent);
}

namespace {

/// The highest recall any score threshold reaches (the last, lowest one); -1 without ground truth.
double highestRecall(const KittiApResult& r) {
  if (r.n_gt == 0) return -1.0;
  return r.recall.empty() ? 0.0 : r.recall.back();
}

/// {metric: {class: {difficulty: ...}}} of every computed metric; with_recall adds recall_max.
nlohmann::json metricsJson(const KittiEvaluationResult& result, bool with_recall) {
  nlohmann::json root = nlohmann::json::object();
  for (KittiMetric m : result.metrics()) {
    nlohmann::json jm = nlohmann::json::object();
    for (KittiClass cls : kKittiClasses) {
      nlohmann::json jc = nlohmann::json::object();
      for (KittiDifficulty d : kKittiDifficulties) {
        const KittiApResult& r = result.get(m, cls, d);
        nlohmann::json jd = apJson(r);
        if (with_recall) {
          const double recall = highestRecall(r);
          jd["recall_max"] = recall < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(recall);
        }
        if (r.bootstrap.resamples > 0) jd["bootstrap"] = bootstrapJson(r.bootstrap);
        jc[kittiDifficultyKey(d)] = jd;
      }
      jm[kittiClassKey(cls)] = jc;
    }
    root[kittiMetricKey(m)] = jm;
  }
  return root;
}

}  // namespace

std::string formatKittiRangeTable(const std::vector<KittiRangeEvaluation>& ranges,
                                  KittiMetric metric, bool recall_sampled) {
  std::ostringstream out;
  if (ranges.empty() || !ranges.front().result.hasMetric(metric)) return out.str();
  out << kittiMetricTitle(metric) << " [" << kittiMetricKey(metric) << "] by range from the sensor"
      << " (each object in its own box centre's bin), "
      << (metric == KittiMetric::kAos ? "AOS" : "AP") << " in %, "
      << ranges.front().result.num_frames << " frames"
      << (recall_sampled ? ", sampled at actual recall levels" : "") << "\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%-11s %-6s | %-26s | %8s | %10s | %s\n", "", "",
                "11-point interpolation", "40-point", "hard found", "ground truth counted");
  out << buf;
  std::snprintf(buf, sizeof(buf), "%-11s %-6s | %8s %8s %8s | %8s | %10s | %5s %5s %5s\n", "class",
                "range", "easy", "moderate", "hard", "moderate", "max recall", "easy", "mod",
                "hard");
  out << buf << std::string(std::string(buf).size() - 1, '-') << "\n";
  for (KittiClass cls : kKittiClasses)
    for (const KittiRangeEvaluation& range : ranges) {
      std::string cells[5];
      int n_gt[3];
      for (KittiDifficulty d : kKittiDifficulties) {
        const KittiApResult& r = range.result.get(metric, cls, d);
        const int k = static_cast<int>(d);
        n_gt[k] = r.n_gt;
        char v[32] = "-";
        if (r.valid) std::snprintf(v, sizeof(v), "%.2f", recall_sampled ? r.ap_11_recall : r.ap_11);
        cells[k] = v;
      }
      const KittiApResult& mod = range.result.get(metric, cls, KittiDifficulty::kModerate);
      const KittiApResult& hard = range.result.get(metric, cls, KittiDifficulty::kHard);
      char v[32] = "-";
      if (mod.valid)
        std::snprintf(v, sizeof(v), "%.2f", recall_sampled ? mod.ap_40_recall : mod.ap_40);
      cells[3] = v;
      const double recall = highestRecall(hard);
      std::snprintf(v, sizeof(v), "%.2f", recall);
      cells[4] = recall < 0.0 ? "-" : v;
      std::snprintf(buf, sizeof(buf), "%-11s %-6s | %8s %8s %8s | %8s | %10s | %5d %5d %5d\n",
                    kittiClassName(cls).c_str(), range.bin.key().c_str(), cells[0].c_str(),
                    cells[1].c_str(), cells[2].c_str(), cells[3].c_str(), cells[4].c_str(), n_gt[0],
                    n_gt[1], n_gt[2]);
      out << buf;
    }
  return out.str();
}

std::string formatScoreSeparationTable(const std::vector<KittiScoreSeparationEntry>& entries) {
  std::ostringstream out;
  char buf[256];
  auto num = [](double x) {
    char v[32] = "-";
    if (std::isfinite(x)) std::snprintf(v, sizeof(v), "%.2f", x);
    return std::string(v);
  };
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const KittiScoreSeparationEntry& e = entries[k];
    if (k == 0 || entries[k - 1].metric != e.metric) {
      if (k > 0) out << "\n";
      out << kittiMetricTitle(e.metric) << " [" << kittiMetricKey(e.metric) << "], "
          << kittiDifficultyKey(e.difficulty)
          << ": scores of true and false detections (every detection taken), quantiles 10 / 50 "
             "/ 90 %, AUC of true against false\n";
      std::snprintf(buf, sizeof(buf), "%-11s | %6s %6s | %-22s | %-22s | %6s\n", "class", "true",
                    "false", "true 10/50/90 %", "false 10/50/90 %", "AUC");
      out << buf << std::string(std::string(buf).size() - 1, '-') << "\n";
    }
    const ScoreSeparation& s = e.separation;
    const std::string t =
        num(s.true_quantiles[0]) + " " + num(s.true_quantiles[2]) + " " + num(s.true_quantiles[4]);
    const std::string f = num(s.false_quantiles[0]) + " " + num(s.false_quantiles[2]) + " " +
                          num(s.false_quantiles[4]);
    std::snprintf(buf, sizeof(buf), "%-11s | %6zu %6zu | %-22s | %-22s | %6s\n",
                  kittiClassName(e.cls).c_str(), s.n_true, s.n_false, t.c_str(), f.c_str(),
                  num(s.auc).c_str());
    out << buf;
  }
  return out.str();
}

std::string kittiResultToJson(const KittiEvaluationResult& result, int indent,
                              const std::vector<KittiRangeEvaluation>& ranges,
                              const std::vector<KittiScoreSeparationEntry>& separations) {
  nlohmann::json root = metricsJson(result, false);
  if (!separations.empty()) {
    auto v = [](double x) {
      return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
    };
    nlohmann::json js = nlohmann::json::object();
    for (const KittiScoreSeparationEntry& e : separations) {
      const ScoreSeparation& s = e.separation;
      nlohmann::json tq = nlohmann::json::array(), fq = nlohmann::json::array(),
                     q = nlohmann::json::array();
      for (std::size_t i = 0; i < kScoreQuantiles.size(); ++i) {
        tq.push_back(v(s.true_quantiles[i]));
        fq.push_back(v(s.false_quantiles[i]));
        q.push_back(kScoreQuantiles[i]);
      }
      js[kittiMetricKey(e.metric)][kittiClassKey(e.cls)][kittiDifficultyKey(e.difficulty)] = {
          {"n_true", s.n_true},   {"n_false", s.n_false},  {"quantiles", q},
          {"true_quantiles", tq}, {"false_quantiles", fq}, {"auc", v(s.auc)}};
    }
    root["score_separation"] = js;
  }
  if (!ranges.empty()) {
    nlohmann::json jr = nlohmann::json::object();
    for (const KittiRangeEvaluation& range : ranges) {
      nlohmann::json jb = metricsJson(range.result, true);
      jb["range_m"] = {range.bin.min_m, std::isinf(range.bin.max_m)
                                            ? nlohmann::json(nullptr)
                                            : nlohmann::json(range.bin.max_m)};
      jr[range.bin.key()] = jb;
    }
    root["range"] = jr;
  }
  return root.dump(indent);
}

void writeKittiResultJson(const KittiEvaluationResult& result, const std::string& path,
                          const std::vector<KittiRangeEvaluation>& ranges,
                          const std::vector<KittiScoreSeparationEntry>& separations) {
  // checked after close
  writeWholeFile(path, kittiResultToJson(result, 2, ranges, separations) + "\n");
}

std::vector<std::string> saveKittiPrCurves(const KittiEvaluationResult& result,
                                           const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw IoError(dir, "cannot create plot directory");
  std::vector<std::string> written;
  for (KittiMetric m : result.metrics()) {
    for (KittiClass cls : kKittiClasses) {
      const std::string stem =
          (fs::path(dir) / (kittiMetricKey(m) + "_" + kittiClassKey(cls))).string();
      std::ostringstream csv;
      csv << "difficulty,index,score_threshold,recall,"
          << (m == KittiMetric::kAos ? "similarity,interpolated_similarity"
                                     : "precision,interpolated_precision")
          << ",tp,fp,fn\n";
      std::vector<PlotSeries> series;
      for (KittiDifficulty d : kKittiDifficulties) {
        const KittiApResult& r = result.get(m, cls, d);
        PlotSeries s;
        const int k = static_cast<int>(d);
        std::string name = kittiDifficultyKey(d);
        name[0] = static_cast<char>(name[0] - 'a' + 'A');
        char label[96];
        std::snprintf(label, sizeof(label), "%-8s AP11 %6.2f  AP40 %6.2f", name.c_str(), r.ap_11,
                      r.ap_40);
        s.label = r.valid ? std::string(label) : name + " (no data)";
        s.color = prCurveColor(k);
        for (std::size_t t = 0; t < r.thresholds.size(); ++t)
          csv << kittiDifficultyKey(d) << ',' << t << ',' << r.thresholds[t] << ',' << r.recall[t]
              << ',' << r.raw_precision[t] << ',' << r.precision[t] << ',' << r.tp[t] << ','
              << r.fp[t] << ',' << r.fn[t] << '\n';
        // As in KITTI's plots: sample i of the 41 drawn at recall i / 40.
        if (r.valid)
          for (std::size_t i = 0; i < r.precision.size(); ++i) {
            s.x.push_back(static_cast<double>(i) / (kKittiRecallSamples - 1));
            s.y.push_back(r.precision[i]);
          }
        series.push_back(std::move(s));
      }
      writeWholeFile(stem + ".csv", csv.str());  // checked after close
      written.push_back(stem + ".csv");
      PrCurvePlotOptions opt;
      opt.title = kittiClassName(cls) + " - " + kittiMetricTitle(m);
      if (m == KittiMetric::kAos) opt.y_label = "Similarity";
      savePrCurvePlot(stem + ".png", series, opt);
      written.push_back(stem + ".png");
    }
  }
  return written;
}

}  // namespace pcl_vote3deep
