// libtorch Conv3d baseline; see torch_baseline.h.  Only this TU includes torch headers.
#include "torch_baseline.h"

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <chrono>
#include <cstring>
#include <sstream>

namespace pcl_vote3deep {
namespace bench {

std::string torchDescription() {
  std::ostringstream s;
  s << "libtorch " << TORCH_VERSION << ", ATen parallel backend "
#if AT_PARALLEL_OPENMP
    << "OpenMP"
#elif AT_PARALLEL_NATIVE
    << "native"
#else
    << "other"
#endif
    << ", oneDNN " << (at::hasMKLDNN() ? "yes" : "no") << ", MKL " << (at::hasMKL() ? "yes" : "no");
  return s.str();
}

struct TorchConv3d::Impl {
  torch::Tensor weight, bias;
  int kx, ky, kz, cin, cout;
};

TorchConv3d::TorchConv3d(const float* w, const float* bias, int kx, int ky, int kz, int cin,
                         int cout)
    : impl_(new Impl) {
  impl_->kx = kx;
  impl_->ky = ky;
  impl_->kz = kz;
  impl_->cin = cin;
  impl_->cout = cout;
  impl_->weight = torch::empty({cout, cin, kx, ky, kz}, torch::kFloat32);
  float* tw = impl_->weight.data_ptr<float>();
  for (int dx = 0; dx < kx; ++dx)
    for (int dy = 0; dy < ky; ++dy)
      for (int dz = 0; dz < kz; ++dz)
        for (int c = 0; c < cin; ++c)
          for (int o = 0; o < cout; ++o)
            tw[((((static_cast<std::size_t>(o) * cin + c) * kx + dx) * ky + dy) * kz) + dz] =
                w[(((static_cast<std::size_t>(dx) * ky + dy) * kz + dz) * cin + c) * cout + o];
  impl_->bias = torch::from_blob(const_cast<float*>(bias), {cout}, torch::kFloat32).clone();
}

TorchConv3d::~TorchConv3d() { delete impl_; }

double TorchConv3d::run(const float* in, int nx, int ny, int nz, float* out, int threads) {
  torch::NoGradGuard no_grad;
  at::set_num_threads(threads);
  const int px = nx + impl_->kx - 1, py = ny + impl_->ky - 1, pz = nz + impl_->kz - 1;
  torch::Tensor x =
      torch::from_blob(const_cast<float*>(in), {1, impl_->cin, px, py, pz}, torch::kFloat32);
  const auto t0 = std::chrono::steady_clock::now();
  torch::Tensor y = torch::conv3d(x, impl_->weight, impl_->bias);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  y = y.contiguous();
  std::memcpy(out, y.data_ptr<float>(),
              sizeof(float) * static_cast<std::size_t>(impl_->cout) * nx * ny * nz);
  return s;
}

}  // namespace bench
}  // namespace pcl_vote3deep
