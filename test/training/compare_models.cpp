// compare_models A B TOL: exit 0 if the two model files have the same architecture and every
// parameter differs by at most TOL * max(1, |a|); prints the largest difference.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "pcl_vote3deep/engine/model_file.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: compare_models A.v3dmodel B.v3dmodel TOLERANCE\n");
    return 2;
  }
  try {
    const auto a = pcl_vote3deep::loadModel(argv[1]);
    const auto b = pcl_vote3deep::loadModel(argv[2]);
    const double tol = std::atof(argv[3]);
    if (!(a.network->description() == b.network->description())) {
      std::printf("architectures differ\n");
      return 1;
    }
    const auto pa = a.network->flatParameters(), pb = b.network->flatParameters();
    double worst = 0.0, worst_abs = 0.0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const double d = std::fabs(static_cast<double>(pa[i]) - pb[i]);
      worst_abs = std::max(worst_abs, d);
      worst = std::max(worst, d / std::max(1.0, std::fabs(static_cast<double>(pa[i]))));
    }
    std::printf("%zu parameters, largest difference %.3g (relative %.3g), tolerance %.3g\n",
                pa.size(), worst_abs, worst, tol);
    return worst <= tol ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_models: %s\n", e.what());
    return 1;
  }
}
