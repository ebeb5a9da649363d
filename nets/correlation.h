#pragma once
// FlowNetC's correlation layer in plain LibTorch ops (CPU and CUDA, differentiable): for every displacement
// (dx, dy) in [-D, D]^2 on a grid of step `stride`, the channel mean of a(x) * b(x + d). Kernel size 1, as
// FlowNetC uses; normalised by the channel count as FlowNetC does.
#include <torch/torch.h>

namespace ddvnb {

struct CorrelationOptions {
  int max_displacement = 20;  // pixels of the feature map
  int stride = 2;             // step between displacements: (2 * max_displacement / stride + 1)^2 outputs
  int OutputChannels() const {
    const int side = 2 * (max_displacement / stride) + 1;
    return side * side;
  }
  void Check() const;
};

class CorrelationImpl : public torch::nn::Module {
 public:
  explicit CorrelationImpl(CorrelationOptions options);
  // (N,C,H,W) x2 -> (N,D*D,H,W); row-major over (dy, dx), dy outer; zero outside b.
  torch::Tensor forward(const torch::Tensor& a, const torch::Tensor& b);
  const CorrelationOptions& options() const { return options_; }

 private:
  CorrelationOptions options_;
};
TORCH_MODULE(Correlation);

}  // namespace ddvnb
