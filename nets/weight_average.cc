#include "nets/weight_average.h"

#include "core/error.h"

namespace ddvnb {
namespace {

void CheckSameShapes(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b, const char* what) {
  if (a.size() != b.size()) throw Error(Cat("weight average: ", a.size(), " ", what, " against ", b.size()));
  for (size_t i = 0; i < a.size(); ++i)
    if (!a[i].sizes().equals(b[i].sizes()))
      throw Error(Cat("weight average: ", what, " ", i, " has shape ", a[i].sizes(), " against ", b[i].sizes()));
}

}  // namespace

void CopyWeights(const torch::nn::Module& from, torch::nn::Module& to) {
  UpdateWeightAverage(to, from, 0.0);
}

void UpdateWeightAverage(torch::nn::Module& average, const torch::nn::Module& net, double decay) {
  if (!(decay >= 0 && decay < 1)) throw Error(Cat("weight average: decay ", decay, " is not in [0, 1)"));
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> averaged = average.parameters(), current = net.parameters();
  CheckSameShapes(averaged, current, "parameters");
  // decay 0 copies: 0 * average would keep a NaN or inf that the destination held.
  for (size_t i = 0; i < averaged.size(); ++i)
    if (decay == 0)
      averaged[i].copy_(current[i]);
    else
      averaged[i].mul_(decay).add_(current[i], 1 - decay);
  const std::vector<torch::Tensor> averaged_buffers = average.buffers(), buffers = net.buffers();
  CheckSameShapes(averaged_buffers, buffers, "buffers");
  for (size_t i = 0; i < buffers.size(); ++i) averaged_buffers[i].copy_(buffers[i]);
}

}  // namespace ddvnb
