// libtorch's dense Conv3d as a vote3deep_bench baseline, behind a plain-pointer API so the
// torch headers (and their ABI flags) stay in torch_baseline.cpp.  Built only when CMake finds
// Torch (VOTE3DEEP_BENCH_HAVE_TORCH).
#pragma once

#include <string>

namespace pcl_vote3deep {
namespace bench {

/// A description of libtorch's build (version, parallel backend, oneDNN), for the report.
std::string torchDescription();

/// Dense conv3d of one box: in is [cin][nx+2I][ny+2J][nz+2K] (already padded with the input
/// cells around the output box), weights in the engine layout
/// w[((dx*ky+dy)*kz+dz)*cin*cout + c*cout + o]; out receives [cout][nx][ny][nz] including the
/// bias.  The weights are converted to torch's [cout][cin][kx][ky][kz] once per call of
/// prepare(); run() times only torch::conv3d.
class TorchConv3d {
 public:
  TorchConv3d(const float* w, const float* bias, int kx, int ky, int kz, int cin, int cout);
  ~TorchConv3d();
  TorchConv3d(const TorchConv3d&) = delete;
  TorchConv3d& operator=(const TorchConv3d&) = delete;

  /// Runs conv3d with `threads` intra-op threads; returns seconds spent inside torch.
  double run(const float* in, int nx, int ny, int nz, float* out, int threads);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace bench
}  // namespace pcl_vote3deep
