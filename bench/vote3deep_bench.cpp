// vote3deep_bench: speed of the sparse voting convolution engine on real KITTI frames, side by
// side with the baselines a user could pick instead -- a straightforward dense convolution
// over the bounding volume, libtorch's dense Conv3d and Open3D's CPU SparseConv -- all run in
// this process on the same input cells and weights, each checked for equal output first.
//
// Cases (per frame, 0.2 m cells, the 6 VoxelFeatureEstimation features):
//   a  first layer 3x3x3, 6 -> 8, ReLU (Model B car's first layer)
//   b  hidden layer 3x3x3, 8 -> 8, ReLU, on a's output
//   c  final car layer (receptive-field kernel), 8 -> 1, linear, on a's output (Model B)
//   d  Model B car forward pass (Network, paperModel('B', defaultClassBox("Car"))) on the frame
//   e  Model D pedestrian forward pass (paperModel('D', defaultClassBox("Pedestrian")))
// Weights are He-normal (Network::initializeHe, seeded); biases are calibrated per output map,
// layer by layer, to minus the 75th percentile of the map's pre-activation over the voted cells
// (clamped <= 0), so each hidden map is active on about a quarter of the voted cells -- trained
// Vote3Deep layers are sparse; untrained zero-bias ones would keep nearly every voted cell.
#include <omp.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app_common.h"
#include "layer_baselines.h"
#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/engine/network.h"
#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/engine/sparse_voting_convolution.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "peak_flops.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;
using namespace pcl_vote3deep::bench;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  std::string data_dir;
  std::vector<std::string> frames;
  std::vector<int> threads{1, 2};
  std::string cases = "abcde";
  int repeats = 5;
  bool quick = false;
  std::string json;
  float cell_size = kDefaultCellSize;
  unsigned seed = 42;
  double keep_quantile = 0.75;
  bool baselines = true;         ///< false: engine only (for profiling)
  float inject_mismatch = 0.0f;  ///< test hook: perturb the baselines' weights
};

struct Machine {
  std::string cpu = "unknown";
  double mhz = 0.0;
  int cores = 1;
  bool avx512 = false;
  double mem_gib = 0.0;
  std::map<int, PeakFlops> peak;  // by thread count
  double theoretical_core_gflops = 0.0;
  std::string loadavg = "unknown";  ///< /proc/loadavg at start: other jobs distort timings
};

Machine describeMachine(const std::vector<int>& threads, double peak_seconds) {
  Machine m;
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    auto val = [&]() {
      const auto p = line.find(':');
      return p == std::string::npos ? std::string() : line.substr(p + 2);
    };
    if (line.rfind("model name", 0) == 0 && m.cpu == "unknown") m.cpu = val();
    if (line.rfind("cpu MHz", 0) == 0 && m.mhz == 0.0) m.mhz = std::atof(val().c_str());
  }
  std::ifstream mi("/proc/meminfo");
  while (std::getline(mi, line))
    if (line.rfind("MemTotal:", 0) == 0)
      m.mem_gib = std::atof(line.c_str() + 9) / (1024.0 * 1024.0);
  m.cores = omp_get_num_procs();
  m.avx512 = __builtin_cpu_supports("avx512f");
  // Two 512-bit FMA ports (Xeon server cores) x 16 floats x 2 flops at the nominal clock.
  m.theoretical_core_gflops = m.mhz * 1e-3 * (m.avx512 ? 2 * 16 * 2 : 2 * 8 * 2);
  for (int t : threads) m.peak[t] = measurePeakFlops(t, peak_seconds);
  std::ifstream la("/proc/loadavg");
  std::getline(la, m.loadavg);
  return m;
}

// ---- grids --------------------------------------------------------------------------------

SparseFeatureGrid loadFrameGrid(const Options& opt, const std::string& frame, std::size_t& points) {
  const std::string path = opt.data_dir + "/velodyne/" + frame + ".bin";
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  loadPointCloud(path, *cloud);
  points = cloud->size();
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(cloud);
  vfe.setCellSize(opt.cell_size);
  if (opt.quick) vfe.setCropBox(Eigen::Vector3f(-8.f, -8.f, -3.f), Eigen::Vector3f(8.f, 8.f, 3.f));
  SparseFeatureGrid grid;
  vfe.computeFeatureGrid(grid);
  if (grid.empty()) throw std::runtime_error("frame " + path + " gave an empty feature grid");
  return grid;
}

// ---- layers and models --------------------------------------------------------------------

std::unique_ptr<SparseVotingConvolution> makeLayer(int cin, int cout, KernelSize k, bool relu,
                                                   unsigned seed) {
  auto layer = std::make_unique<SparseVotingConvolution>(cin, cout, k, relu);
  std::mt19937 rng(seed);
  std::normal_distribution<float> he(0.0f, std::sqrt(2.0f / static_cast<float>(k.volume() * cin)));
  for (float& w : layer->weights()) w = he(rng);
  std::fill(layer->biases().begin(), layer->biases().end(), 0.0f);
  return layer;
}

/// Sets each bias to minus the keep-quantile of that map's pre-activation over the voted cells
/// of `in` (clamped to <= 0).
void calibrateBiases(SparseVotingConvolution& layer, const SparseFeatureGrid& in, double q) {
  SparseVotingConvolution linear(layer.inChannels(), layer.outChannels(), layer.kernel(), false);
  linear.weights() = layer.weights();
  std::fill(linear.biases().begin(), linear.biases().end(), 0.0f);
  SparseFeatureGrid pre;
  linear.forward(in, pre);
  for (int o = 0; o < layer.outChannels(); ++o) {
    std::vector<float> v(pre.size());
    for (std::size_t r = 0; r < pre.size(); ++r) v[r] = pre.row(r)[o];
    float b = 0.0f;
    if (!v.empty()) {
      const std::size_t i =
          std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
      b = -v[i];
    }
    layer.biases()[static_cast<std::size_t>(o)] = std::min(0.0f, b);
  }
}

/// Calibrates the biases of every layer in turn on the activations the network produces.
void calibrateNetwork(Network& net, const SparseFeatureGrid& in, double q) {
  SparseFeatureGrid cur = in, next;
  for (std::size_t i = 0; i < net.numLayers(); ++i) {
    calibrateBiases(net.layer(i), cur, q);
    if (i + 1 < net.numLayers()) {
      net.layer(i).forward(cur, next);
      std::swap(cur, next);
    }
  }
}

std::string kernelName(const KernelSize& k) {
  return std::to_string(k.x) + "x" + std::to_string(k.y) + "x" + std::to_string(k.z);
}

std::string modelName(const Network& net) {
  std::string s;
  int cin = net.inputChannels();
  for (std::size_t i = 0; i < net.numLayers(); ++i) {
    const auto& l = net.layer(i);
    if (i) s += ", ";
    s +=
        kernelName(l.kernel()) + " " + std::to_string(cin) + "->" + std::to_string(l.outChannels());
    cin = l.outChannels();
  }
  return s;
}

struct EngineRun {
  std::map<int, double> median_seconds;  // by threads
  double max_thread_rel_diff = 0.0;
  LayerStats stats;
};

/// Largest relative difference between two grids with the same cell set (throws otherwise).
double compareGrids(const SparseFeatureGrid& a, const SparseFeatureGrid& b, const char* what) {
  if (a.size() != b.size() || a.channels() != b.channels())
    throw std::runtime_error(std::string(what) +
                             ": outputs differ in cell count between thread counts");
  double scale = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r)
    for (int c = 0; c < a.channels(); ++c) scale = std::max(scale, std::abs(double(a.row(r)[c])));
  double md = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r) {
    const std::int64_t rb = b.find(a.coord(r));
    if (rb < 0)
      throw std::runtime_error(std::string(what) +
                               ": output cell sets differ between thread counts");
    for (int c = 0; c < a.channels(); ++c)
      md = std::max(md, std::abs(double(a.row(r)[c]) - b.row(rb)[c]) / std::max(scale, 1e-30));
  }
  if (md > 1e-4)
    throw std::runtime_error(std::string(what) +
                             ": outputs depend on the thread count (rel. diff " +
                             std::to_string(md) + ")");
  return md;
}

/// Times fn(out, stats) for every thread count; out of the first thread count is kept.
template <typename Fn>
EngineRun timeEngine(const Options& opt, const char* what, SparseFeatureGrid& out, Fn fn) {
  EngineRun er;
  bool first = true;
  for (int t : opt.threads) {
    omp_set_num_threads(t);
    SparseFeatureGrid o;
    LayerStats st;
    fn(o, st);  // warm-up
    std::vector<double> ts;
    for (int r = 0; r < opt.repeats; ++r) {
      const auto t0 = Clock::now();
      fn(o, st);
      ts.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    er.median_seconds[t] = median(ts);
    if (first) {
      out = o;
      er.stats = st;
      first = false;
    } else {
      er.max_thread_rel_diff = std::max(er.max_thread_rel_diff, compareGrids(out, o, what));
    }
  }
  return er;
}

// ---- reporting ----------------------------------------------------------------------------

struct Report {
  nlohmann::json records = nlohmann::json::array();
};

std::string fmt(double v, int prec = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

void printCase(const Options& opt, const Machine& m, Report& rep, const std::string& frame,
               const std::string& case_id, const std::string& title, std::size_t cells_in,
               std::size_t cells_voted, std::size_t cells_out, std::uint64_t macs,
               const EngineRun& er, const std::vector<BaselineTiming>& base,
               const std::vector<std::string>& unavailable, const std::vector<std::string>& checks,
               const std::string& extra) {
  std::cout << "\n### Case " << case_id << ": " << title << " (frame " << frame << ")\n";
  std::cout << "cells in " << cells_in << ", voted " << cells_voted << ", out " << cells_out
            << ", multiply-adds needed " << fmt(double(macs) * 1e-9, 3) << " G";
  if (er.median_seconds.count(1) && er.median_seconds.count(2))
    std::cout << ", engine 2-thread speed-up "
              << fmt(er.median_seconds.at(1) / er.median_seconds.at(2)) << "x";
  std::cout << ", thread-count max rel. diff " << er.max_thread_rel_diff << "\n";
  if (!extra.empty()) std::cout << extra;
  for (const auto& c : checks) std::cout << "check: " << c << "\n";
  for (const auto& u : unavailable) std::cout << "baseline unavailable: " << u << "\n";

  std::vector<std::string> names;
  for (const auto& b : base)
    if (std::find(names.begin(), names.end(), b.implementation) == names.end())
      names.push_back(b.implementation);
  std::cout << "\n| implementation | threads | median ms | GFLOP/s | % of nominal peak |";
  for (const auto& n : names) std::cout << " vs " << n << " |";
  std::cout << "\n|---|---:|---:|---:|---:|";
  for (std::size_t i = 0; i < names.size(); ++i) std::cout << "---:|";
  std::cout << "\n";
  auto baseFor = [&](const std::string& n, int t) -> const BaselineTiming* {
    for (const auto& b : base)
      if (b.implementation == n && b.threads == t) return &b;
    return nullptr;
  };
  for (int t : opt.threads) {
    const double s = er.median_seconds.at(t);
    const double gf = 2.0 * double(macs) / s * 1e-9;
    const double pk = m.theoretical_core_gflops * t;
    const double pk_meas = m.peak.count(t) ? m.peak.at(t).gflops : 0.0;
    std::cout << "| **engine** | " << t << " | " << fmt(s * 1e3, 3) << " | " << fmt(gf, 1) << " | "
              << fmt(pk > 0 ? 100.0 * gf / pk : 0.0, 1) << " |";
    nlohmann::json j{{"frame", frame},
                     {"case", case_id},
                     {"title", title},
                     {"implementation", "engine"},
                     {"threads", t},
                     {"cells_in", cells_in},
                     {"cells_voted", cells_voted},
                     {"cells_out", cells_out},
                     {"multiply_adds", macs},
                     {"median_ms", s * 1e3},
                     {"gflops", gf},
                     {"fraction_of_peak", pk > 0 ? gf / pk : 0.0},
                     {"fraction_of_measured_peak", pk_meas > 0 ? gf / pk_meas : 0.0},
                     {"repeats", opt.repeats},
                     {"extrapolated", false}};
    for (const auto& n : names) {
      const BaselineTiming* b = baseFor(n, t);
      if (b) {
        std::cout << " " << fmt(b->median_seconds / s, 1) << "x |";
        j["ratio_to_" + n] = b->median_seconds / s;
      } else {
        std::cout << " - |";
      }
    }
    std::cout << "\n";
    rep.records.push_back(j);
  }
  for (const auto& n : names)
    for (int t : opt.threads) {
      const BaselineTiming* b = baseFor(n, t);
      if (!b) continue;
      const double gf = 2.0 * double(b->multiply_adds) / b->median_seconds * 1e-9;
      const double pk = m.theoretical_core_gflops * t;
      const double pk_meas = m.peak.count(t) ? m.peak.at(t).gflops : 0.0;
      std::cout << "| " << n << " | " << t << " | " << fmt(b->median_seconds * 1e3, 1) << " | "
                << fmt(gf, 1) << " | " << fmt(pk > 0 ? 100.0 * gf / pk : 0.0, 1) << " |";
      for (std::size_t i = 0; i < names.size(); ++i) std::cout << " |";
      std::cout << "\n";
      rep.records.push_back(
          nlohmann::json{{"frame", frame},
                         {"case", case_id},
                         {"title", title},
                         {"implementation", n},
                         {"threads", t},
                         {"cells_in", cells_in},
                         {"cells_voted", cells_voted},
                         {"cells_out", cells_out},
                         {"multiply_adds", b->multiply_adds},
                         {"median_ms", b->median_seconds * 1e3},
                         {"gflops", gf},
                         {"fraction_of_peak", pk > 0 ? gf / pk : 0.0},
                         {"fraction_of_measured_peak", pk_meas > 0 ? gf / pk_meas : 0.0},
                         {"repeats", opt.repeats},
                         {"extrapolated", b->measured_fraction < 1.0},
                         {"measured_fraction", b->measured_fraction},
                         {"note", b->note},
                         {"engine_speedup", b->median_seconds / er.median_seconds.at(t)}});
    }
  std::cout << "notes:";
  for (const auto& n : names)
    for (const auto& b : base)
      if (b.implementation == n) {
        std::cout << " " << n << ": " << b.note << ";";
        break;
      }
  std::cout << "\n";
  std::cout.flush();
}

std::uint64_t neededMacs(const SparseVotingConvolution& l, const SparseFeatureGrid& in) {
  return static_cast<std::uint64_t>(in.size()) * l.kernel().volume() * l.inChannels() *
         l.outChannels();
}

BaselineBudget budgetFor(const Options& opt) {
  BaselineBudget b;
  b.repeats = opt.repeats;
  b.threads = opt.threads;
  b.weight_perturbation = opt.inject_mismatch;
  if (opt.quick) {
    b.dense_seconds = b.torch_seconds = b.open3d_seconds = 0.01;
    b.pilot_macs = 2e6;
  }
  return b;
}

/// One layer case: engine timing, baselines, table.
void layerCase(const Options& opt, const Machine& m, Report& rep, const std::string& frame,
               const std::string& id, const std::string& title,
               const SparseVotingConvolution& layer, const SparseFeatureGrid& in,
               SparseFeatureGrid& out) {
  const EngineRun er =
      timeEngine(opt, title.c_str(), out,
                 [&](SparseFeatureGrid& o, LayerStats& st) { layer.forward(in, o, &st); });
  const auto bl = opt.baselines
                      ? runLayerBaselines(layer, in, out, er.stats.cells_voted, budgetFor(opt))
                      : LayerBaselineResult{};
  printCase(opt, m, rep, frame, id, title, in.size(), er.stats.cells_voted, out.size(),
            neededMacs(layer, in), er, bl.timings, bl.unavailable, bl.checks, "");
}

/// A model case: Network::forward timed as one pass; baselines summed over layers.  Also times
/// Network::forwardScores (the detector's path: only cells above a threshold, here the 99th
/// percentile of the scores, are returned) as "engine scores".
void modelCase(const Options& opt, const Machine& m, Report& rep, const std::string& frame,
               const std::string& id, const std::string& title, const Network& net,
               const SparseFeatureGrid& in) {
  SparseFeatureGrid out;
  const EngineRun er =
      timeEngine(opt, title.c_str(), out, [&](SparseFeatureGrid& o, LayerStats& st) {
        std::vector<LayerStats> per_layer;
        o = net.forward(in, &per_layer);
        st = per_layer.back();
      });
  float threshold = 0.0f;
  if (out.size()) {
    std::vector<float> sc(out.size());
    for (std::size_t r = 0; r < out.size(); ++r) sc[r] = out.row(r)[0];
    const std::size_t i = sc.size() * 99 / 100;
    std::nth_element(sc.begin(), sc.begin() + static_cast<std::ptrdiff_t>(i), sc.end());
    threshold = sc[i];
  }
  std::map<int, double> score_seconds;
  std::size_t n_scores = 0;
  for (int t : opt.threads) {
    omp_set_num_threads(t);
    n_scores = net.forwardScores(in, threshold).size();
    std::vector<double> ts;
    for (int r = 0; r < opt.repeats; ++r) {
      const auto t0 = Clock::now();
      n_scores = net.forwardScores(in, threshold).size();
      ts.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    score_seconds[t] = median(ts);
  }
  std::vector<const SparseVotingConvolution*> layers;
  for (std::size_t i = 0; i < net.numLayers(); ++i) layers.push_back(&net.layer(i));
  // Per-layer inputs (from the engine, already checked layer by layer below) and baselines.
  std::vector<BaselineTiming> sum;
  std::vector<std::string> unavailable, checks;
  std::ostringstream extra;
  std::uint64_t macs = 0;
  SparseFeatureGrid cur = in, next;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    omp_set_num_threads(opt.threads.back());
    LayerStats st;
    layers[i]->forward(cur, next, &st);
    macs += neededMacs(*layers[i], cur);
    extra << "  layer " << i + 1 << " " << kernelName(layers[i]->kernel()) << " "
          << layers[i]->inChannels() << "->" << layers[i]->outChannels() << ": cells in "
          << cur.size() << ", voted " << st.cells_voted << ", out " << next.size()
          << ", multiply-adds " << fmt(double(neededMacs(*layers[i], cur)) * 1e-9, 3) << " G\n";
    const auto bl = opt.baselines
                        ? runLayerBaselines(*layers[i], cur, next, st.cells_voted, budgetFor(opt))
                        : LayerBaselineResult{};
    for (const auto& c : bl.checks) checks.push_back("layer " + std::to_string(i + 1) + " " + c);
    if (i == 0) unavailable = bl.unavailable;
    for (const auto& t : bl.timings) {
      auto it = std::find_if(sum.begin(), sum.end(), [&](const BaselineTiming& s) {
        return s.implementation == t.implementation && s.threads == t.threads;
      });
      const std::string layer_note = "layer " + std::to_string(i + 1) + " " + t.note;
      if (it == sum.end()) {
        sum.push_back(t);
        sum.back().note = "sum over layers; " + layer_note;
      } else {
        it->median_seconds += t.median_seconds;
        it->multiply_adds += t.multiply_adds;
        it->measured_fraction = std::min(it->measured_fraction, t.measured_fraction);
        it->note += "; " + layer_note;
      }
    }
    cur.reset(0);
    std::swap(cur, next);
  }
  extra << "  engine scores (Network::forwardScores, threshold " << threshold << ", " << n_scores
        << " cells returned):";
  for (const auto& st : score_seconds) {
    extra << " " << st.first << " thread(s) " << fmt(st.second * 1e3, 3) << " ms;";
    rep.records.push_back(nlohmann::json{{"frame", frame},
                                         {"case", id},
                                         {"title", title},
                                         {"implementation", "engine_scores"},
                                         {"threads", st.first},
                                         {"cells_in", in.size()},
                                         {"cells_out", n_scores},
                                         {"multiply_adds", macs},
                                         {"median_ms", st.second * 1e3},
                                         {"repeats", opt.repeats},
                                         {"extrapolated", false}});
  }
  extra << "\n";
  printCase(opt, m, rep, frame, id, title, in.size(), er.stats.cells_voted, out.size(), macs, er,
            sum, unavailable, checks, extra.str());
}

int run(int argc, char** argv) {
  {
    Options opt;
    std::string frames = "000000", threads = "1,2";
    po::options_description desc(
        "vote3deep_bench: sparse voting convolution vs dense, Open3D, libtorch");
    auto add = desc.add_options();
    add("help,h", "this help");
    add("data", po::value(&opt.data_dir)->default_value(VOTE3DEEP_BENCH_DATA_DIR),
        "KITTI sample folder (holds velodyne/<id>.bin)");
    add("frames", po::value(&frames)->default_value(frames), "comma-separated frame ids");
    add("repeats", po::value(&opt.repeats)->default_value(opt.repeats),
        "timed runs per figure (median)");
    add("threads,t", po::value(&threads)->default_value(threads), "comma-separated thread counts");
    add("cases", po::value(&opt.cases)->default_value(opt.cases), "subset of the cases a..e");
    add("cell-size", po::value(&opt.cell_size)->default_value(opt.cell_size),
        "cell size in metres");
    add("seed", po::value(&opt.seed)->default_value(opt.seed), "weight seed");
    add("quick", po::bool_switch(&opt.quick),
        "CI smoke run: 16 m x 16 m crop, small budgets, 1 repeat");
    add("bias-quantile", po::value(&opt.keep_quantile)->default_value(opt.keep_quantile),
        "biases = -(this quantile) of each map's pre-activation: higher = sparser layers");
    add("no-baselines", "time the engine only (for profiling)");
    add("inject-mismatch", po::value(&opt.inject_mismatch),
        "test of the output checks: scale the baselines' weights by (1 + this); must fail");
    add("json", po::value(&opt.json), "also write every figure to this JSON file");
    {
      std::ostringstream usage;
      usage << desc;
      app::setUsage(usage.str());
    }
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    po::notify(vm);
    opt.baselines = !vm.count("no-baselines");
    opt.frames = app::parseNameList("--frames", frames);
    opt.threads = app::parseIntList("--threads", threads, 1, 1024);
    if (opt.quick && vm["repeats"].defaulted()) opt.repeats = 1;
    if (!(opt.keep_quantile >= 0.0 && opt.keep_quantile < 1.0))
      throw app::UsageError("--bias-quantile must be in [0, 1)");
    if (opt.frames.empty()) throw app::UsageError("--frames needs at least one frame id");
    if (opt.repeats < 1) throw app::UsageError("--repeats must be >= 1");
    if (!(opt.cell_size > 0.0f) || !std::isfinite(opt.cell_size))
      throw app::UsageError("--cell-size must be a positive finite size in metres");
    if (opt.cases.empty() || opt.cases.find_first_not_of("abcde") != std::string::npos)
      throw app::UsageError("--cases '" + opt.cases +
                            "' must be one or more of the letters a, b, c, d, e");

    const Machine m = describeMachine(opt.threads, opt.quick ? 0.03 : 0.2);
    std::cout << "# vote3deep_bench\nmachine: " << m.cpu << ", " << m.cores << " cores, "
              << fmt(m.mhz, 0) << " MHz (cpuinfo), AVX-512 " << (m.avx512 ? "yes" : "no") << ", "
              << fmt(m.mem_gib, 1) << " GiB\n";
    std::cout << "peak (measured FMA loop): ";
    for (const auto& p : m.peak)
      std::cout << p.first << " thread(s) " << fmt(p.second.gflops, 1) << " GFLOP/s ("
                << p.second.isa << "); ";
    std::cout << "nominal " << fmt(m.theoretical_core_gflops, 1)
              << " GFLOP/s per core (2 x 512-bit FMA x 16 floats x 2 flops x cpuinfo MHz), "
                 "the '% of nominal peak' denominator (x threads)\n";
    std::cout << "load average at start: " << m.loadavg << "\n";
    {
      const double load1 = std::atof(m.loadavg.c_str());
      if (load1 > 0.5)
        std::cout << "WARNING: the machine is busy (load " << load1
                  << "); multi-thread timings and the measured peak will be low\n";
    }
    for (const auto& s : baselineBuildStatus()) std::cout << "baseline " << s << "\n";
    std::cout << "weights He-normal (seed " << opt.seed << "), biases = -q" << opt.keep_quantile
              << " of each map's pre-activation (<= 0); repeats " << opt.repeats
              << (opt.quick ? ", QUICK mode (cropped to 16 m x 16 m)" : "") << "\n";

    Report rep;
    auto want = [&](char c) { return opt.cases.find(c) != std::string::npos; };
    for (const auto& frame : opt.frames) {
      std::size_t points = 0;
      const SparseFeatureGrid grid = loadFrameGrid(opt, frame, points);
      std::cout << "\n## frame " << frame << ": " << points << " points, " << grid.size()
                << " occupied cells at " << opt.cell_size << " m\n";
      omp_set_num_threads(opt.threads.back());
      const float cs = opt.cell_size;
      // Model B car and Model D pedestrian from engine-core's Table I builder, He-initialised,
      // biases calibrated layer by layer on this frame.
      Network car(paperModel('B', defaultClassBox("Car"), cs));
      car.initializeHe(opt.seed + 1);
      calibrateNetwork(car, grid, opt.keep_quantile);
      Network ped(paperModel('D', defaultClassBox("Pedestrian"), cs));
      ped.initializeHe(opt.seed + 2);
      calibrateNetwork(ped, grid, opt.keep_quantile);
      const SparseVotingConvolution& l1 = car.layer(0);
      const SparseVotingConvolution& lcar = car.layer(1);
      SparseFeatureGrid h1;
      l1.forward(grid, h1);
      // Case b: a hidden 3x3x3 8->8 layer (Model D's second layer shape) on case a's output.
      auto l2 = makeLayer(8, 8, {3, 3, 3}, true, opt.seed + 3);
      calibrateBiases(*l2, h1, opt.keep_quantile);

      SparseFeatureGrid out_a, out_b, out_c;
      if (want('a') || want('b') || want('c'))
        layerCase(opt, m, rep, frame, "a", "first layer 3x3x3, 6->8, ReLU", l1, grid, out_a);
      if (want('b'))
        layerCase(opt, m, rep, frame, "b", "hidden layer 3x3x3, 8->8, ReLU", *l2, out_a, out_b);
      if (want('c'))
        layerCase(opt, m, rep, frame, "c",
                  "final car layer " + kernelName(lcar.kernel()) + ", 8->1, linear", lcar, out_a,
                  out_c);
      if (want('d'))
        modelCase(opt, m, rep, frame, "d", "Model B car forward (" + modelName(car) + ")", car,
                  grid);
      if (want('e'))
        modelCase(opt, m, rep, frame, "e", "Model D pedestrian forward (" + modelName(ped) + ")",
                  ped, grid);
    }

    if (!opt.json.empty()) {
      nlohmann::json j;
      j["machine"] = {{"cpu", m.cpu},
                      {"cores", m.cores},
                      {"mhz", m.mhz},
                      {"avx512", m.avx512},
                      {"memory_gib", m.mem_gib},
                      {"loadavg_at_start", m.loadavg},
                      {"nominal_core_gflops", m.theoretical_core_gflops}};
      for (const auto& p : m.peak)
        j["peak_gflops"][std::to_string(p.first)] = {{"gflops", p.second.gflops},
                                                     {"isa", p.second.isa}};
      j["baselines"] = baselineBuildStatus();
      j["options"] = {{"frames", opt.frames},
                      {"threads", opt.threads},
                      {"repeats", opt.repeats},
                      {"quick", opt.quick},
                      {"cell_size", opt.cell_size},
                      {"seed", opt.seed},
                      {"bias_quantile", opt.keep_quantile}};
      j["results"] = rep.records;
      writeWholeFile(opt.json, j.dump(2) + "\n");  // checked after close
      std::cout << "\nwrote " << opt.json << "\n";
    }
    return 0;
  }
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_bench", argc, argv, run); }
