#include "pcl_vote3deep/engine/paper_models.h"

#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

namespace {
std::string kernelText(const KernelSize& k) {
  return std::to_string(k.x) + "x" + std::to_string(k.y) + "x" + std::to_string(k.z);
}
}  // namespace

ObjectBox defaultClassBox(const std::string& class_name) {
  std::string c;
  for (char ch : class_name) c += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (c == "car") return ObjectBox{4.5f, 1.9f, 1.7f};
  if (c == "pedestrian") return ObjectBox{1.0f, 0.9f, 1.9f};
  if (c == "cyclist") return ObjectBox{1.9f, 0.9f, 1.9f};
  throw std::invalid_argument("defaultClassBox: no default box for class '" + class_name +
                              "' (known: Car, Pedestrian, Cyclist)");
}

KernelSize receptiveFieldForBox(const ObjectBox& box, float cell_size, float margin_cells) {
  if (!(cell_size > 0.0f) || !std::isfinite(cell_size))
    throw std::invalid_argument("receptiveFieldForBox: cell size must be positive");
  if (!(margin_cells >= 0.0f))
    throw std::invalid_argument("receptiveFieldForBox: margin must be >= 0");
  auto axis = [&](float size, const char* name) {
    if (!(size > 0.0f) || !std::isfinite(size))
      throw std::invalid_argument(std::string("receptiveFieldForBox: box ") + name +
                                  " must be positive");
    const double cells = static_cast<double>(size) / cell_size + margin_cells;
    int n = static_cast<int>(std::ceil(cells - 1e-6));
    if (n < 1) n = 1;
    if (n % 2 == 0) ++n;
    return n;
  };
  return KernelSize{axis(box.length, "length"), axis(box.width, "width"),
                    axis(box.height, "height")};
}

ModelDescription paperModel(char model, const KernelSize& total_rf, int hidden_filters,
                            int input_channels) {
  std::vector<int> hidden;
  switch (std::toupper(static_cast<unsigned char>(model))) {
    case 'A':
      break;
    case 'B':
      hidden = {3};
      break;
    case 'C':
      hidden = {5};
      break;
    case 'D':
      hidden = {3, 3};
      break;
    case 'E':
      hidden = {5, 3};
      break;
    default:
      throw std::invalid_argument(std::string("paperModel: unknown model '") + model +
                                  "' (Table I has A-E)");
  }
  if (hidden_filters <= 0)
    throw std::invalid_argument("paperModel: hidden_filters must be positive");
  ModelDescription d;
  d.name = std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(model))));
  d.input_channels = input_channels;
  KernelSize last = total_rf;
  for (int k : hidden) {
    d.layers.push_back(LayerDescription{KernelSize{k, k, k}, hidden_filters, true});
    last.x -= k - 1;
    last.y -= k - 1;
    last.z -= k - 1;
  }
  if (last.x < 1 || last.y < 1 || last.z < 1 || last.x % 2 == 0 || last.y % 2 == 0 ||
      last.z % 2 == 0)
    throw std::invalid_argument("paperModel: receptive field " + kernelText(total_rf) +
                                " is too small or even for model " + d.name);
  d.layers.push_back(LayerDescription{last, 1, false});
  d.validate();
  return d;
}

ModelDescription paperModel(char model, const ObjectBox& box, float cell_size, int hidden_filters,
                            int input_channels) {
  return paperModel(model, receptiveFieldForBox(box, cell_size), hidden_filters, input_channels);
}

}  // namespace pcl_vote3deep
