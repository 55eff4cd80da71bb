// vote3deep_plot: draws a line chart PNG from a small JSON description -- the report's study
// plots (the paper's Fig. 4 model comparison, Table III's sparsity study) are made with it:
//   {"title": "...", "x_label": "...", "y_label": "...",
//    "series": [{"label": "Model A", "x": [8, 16, 32], "y": [10.5, 12.0, null]}, ...]}
// null (or a missing point) in y leaves a gap.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/training/training_curves.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

constexpr std::uint64_t kMaxSpecBytes = 16u << 20;

// Distinct colours for up to eight series (then they repeat).
Rgb seriesColor(std::size_t i) {
  static const Rgb kColors[] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                                {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {80, 80, 80}};
  return kColors[i % (sizeof(kColors) / sizeof(kColors[0]))];
}

std::vector<double> numbers(const nlohmann::json& a, const std::string& file,
                            const std::string& what) {
  if (!a.is_array()) throw IoError(file, what + " must be an array of numbers");
  std::vector<double> out;
  for (const auto& v : a) {
    if (v.is_null())
      out.push_back(std::numeric_limits<double>::quiet_NaN());
    else if (v.is_number())
      out.push_back(v.get<double>());
    else
      throw IoError(file, what + " holds a value that is neither a number nor null");
  }
  return out;
}

int run(int argc, char** argv) {
  std::string spec_path, out_path, width = "640", height = "420";
  po::options_description desc(
      "vote3deep_plot: a line chart PNG from a JSON description\n"
      "  {\"title\", \"x_label\", \"y_label\", \"series\": [{\"label\", \"x\": [..], "
      "\"y\": [..]}]}\n"
      "usage: vote3deep_plot SPEC.json -o OUT.png [options]\n"
      "Options");
  desc.add_options()("help,h", "show this help")("input", po::value(&spec_path),
                                                 "SPEC.json (positional): the chart description")(
      "output,o", po::value(&out_path), "PNG file to write")(
      "width", po::value(&width)->default_value("640"), "image width in pixels")(
      "height", po::value(&height)->default_value("420"), "image height in pixels");
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (!app::parseCommandLine(
          argc, argv, desc, pos, vm,
          {{"--spec", "", "SPEC.json as an argument"}, {"--out", "--output", "-o/--output"}}))
    return app::kExitSuccess;
  if (spec_path.empty()) throw app::UsageError("no SPEC.json given");
  if (out_path.empty()) throw app::UsageError("-o/--output OUT.png is required");
  const int w = app::parseInteger<int>("--width", width, 200, 8000);
  const int h = app::parseInteger<int>("--height", height, 150, 8000);

  nlohmann::json spec;
  try {
    spec = nlohmann::json::parse(readWholeFile(spec_path, kMaxSpecBytes));
  } catch (const nlohmann::json::exception& e) {
    throw IoError(spec_path, std::string("not valid JSON: ") + e.what());
  }
  if (!spec.is_object() || !spec.contains("series") || !spec["series"].is_array())
    throw IoError(spec_path, "needs an object with a \"series\" array");
  std::vector<CurveSeries> series;
  for (std::size_t i = 0; i < spec["series"].size(); ++i) {
    const auto& s = spec["series"][i];
    const std::string what = "series " + std::to_string(i + 1);
    if (!s.is_object() || !s.contains("x") || !s.contains("y"))
      throw IoError(spec_path, what + " needs \"x\" and \"y\" arrays");
    CurveSeries c;
    c.label = s.value("label", what);
    c.x = numbers(s["x"], spec_path, what + " x");
    c.y = numbers(s["y"], spec_path, what + " y");
    if (c.x.size() != c.y.size()) throw IoError(spec_path, what + ": x and y differ in length");
    for (double v : c.x)
      if (!std::isfinite(v)) throw IoError(spec_path, what + ": x values must be numbers");
    c.color = seriesColor(i);
    series.push_back(std::move(c));
  }
  if (series.empty()) throw IoError(spec_path, "\"series\" is empty: nothing to draw");
  drawCurves(series, spec.value("title", std::string()), spec.value("x_label", std::string()),
             spec.value("y_label", std::string()), w, h)
      .savePng(out_path);
  std::printf("wrote %s (%zu series)\n", out_path.c_str(), series.size());
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_plot", argc, argv, run); }
