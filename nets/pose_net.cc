#include "nets/pose_net.h"

#include <cmath>

#include "core/error.h"

namespace ddvnb {
namespace nn = torch::nn;

namespace {
// FlowNetC's unit: conv (+ batch norm, as FlowNetC-BN) + LeakyReLU(0.1), appended to `layers`.
void AddBlock(nn::Sequential& layers, int in, int out, int kernel, int stride, bool batch_norm) {
  layers->push_back(nn::Conv2d(
      nn::Conv2dOptions(in, out, kernel).stride(stride).padding((kernel - 1) / 2).bias(!batch_norm)));
  if (batch_norm) layers->push_back(nn::BatchNorm2d(out));
  layers->push_back(nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.1).inplace(true)));
}
}  // namespace

void PoseNetOptions::Check() const {
  CheckOption(width > 0 && width <= 4, "pose_net", "width", "must be in (0, 4]", width);
  CheckOption(translation_scale_mm > 0, "pose_net", "translation_scale_mm", "must be > 0", translation_scale_mm);
  CheckOption(rotation_scale_rad > 0, "pose_net", "rotation_scale_rad", "must be > 0", rotation_scale_rad);
  CheckOption(input_gain > 0, "pose_net", "input_gain", "must be > 0", input_gain);
  correlation.Check();
}

std::string PoseNetOptions::Describe() const {
  return Cat("PoseNet(width=", width, ",corr=", correlation.max_displacement, "/", correlation.stride,
             ",gain=", input_gain,
             batch_norm ? ",bn" : "", mean_depth_input ? ",mean_depth" : "", ")");
}

PoseNetImpl::PoseNetImpl(PoseNetOptions options) : options_(options) {
  options_.Check();
  const bool bn = options_.batch_norm;
  const auto c = [&](int channels) { return std::max(1, int(std::lround(channels * options_.width))); };
  nn::Sequential encoder;
  AddBlock(encoder, 1, c(64), 7, 2, bn);  // conv1
  AddBlock(encoder, c(64), c(128), 5, 2, bn);  // conv2
  AddBlock(encoder, c(128), c(256), 5, 2, bn);  // conv3
  encoder_ = register_module("encoder", encoder);
  correlation_ = register_module("correlation", Correlation(options_.correlation));
  nn::Sequential redirect;
  AddBlock(redirect, c(256), c(32), 1, 1, bn);  // conv_redir
  redirect_ = register_module("redirect", redirect);
  nn::Sequential trunk;
  const int level_channels = options_.mean_depth_input ? 1 : 0;
  AddBlock(trunk, c(32) + options_.correlation.OutputChannels() + level_channels, c(256), 3, 1, bn);  // conv3_1
  AddBlock(trunk, c(256), c(512), 3, 2, bn);   // conv4
  AddBlock(trunk, c(512), c(512), 3, 1, bn);   // conv4_1
  AddBlock(trunk, c(512), c(512), 3, 2, bn);   // conv5
  AddBlock(trunk, c(512), c(512), 3, 1, bn);   // conv5_1
  AddBlock(trunk, c(512), c(1024), 3, 2, bn);  // conv6
  AddBlock(trunk, c(1024), c(1024), 3, 1, bn); // conv6_1
  trunk_ = register_module("trunk", trunk);
  // Five conv blocks regress the pose.
  nn::Sequential head;
  AddBlock(head, c(1024), c(512), 3, 1, bn);
  AddBlock(head, c(512), c(256), 3, 1, bn);
  AddBlock(head, c(256), c(128), 3, 1, bn);
  AddBlock(head, c(128), c(64), 3, 1, bn);
  auto regress = nn::Conv2d(nn::Conv2dOptions(c(64), 6, 1));
  head->push_back(regress);
  head_ = register_module("head", head);
  // He initialisation for LeakyReLU(0.1), as FlowNet does: activations keep their scale through the 20 layers
  // (LibTorch's default shrinks them ~0.6x a layer, and the head then learns a thousand times slower).
  torch::NoGradGuard no_grad;
  for (auto& module : modules(/*include_self=*/false))
    if (auto* conv = module->as<nn::Conv2d>()) {
      torch::nn::init::kaiming_normal_(conv->weight, 0.1, torch::kFanIn, torch::kLeakyReLU);
      if (conv->bias.defined()) conv->bias.zero_();
    }
  // Start near the identity motion: small output weights.
  regress->weight.mul_(0.01);
}

torch::Tensor PoseNetImpl::Encode(const torch::Tensor& depth) { return encoder_->forward(depth); }

torch::Tensor PoseNetImpl::forward(const torch::Tensor& depth_a, const torch::Tensor& depth_b) {
  TORCH_CHECK(depth_a.dim() == 4 && depth_a.size(1) == 1 && depth_a.sizes() == depth_b.sizes(),
              "pose net expects two (N,1,H,W) depth maps of one shape, got ", depth_a.sizes(), " and ", depth_b.sizes());
  TORCH_CHECK(depth_a.size(2) % 64 == 0 && depth_a.size(3) % 64 == 0, "pose net needs sides divisible by 64, got ",
              depth_a.sizes());
  const torch::Tensor center = (depth_a.mean({1, 2, 3}, true) + depth_b.mean({1, 2, 3}, true)) / 2;
  const double gain = options_.input_gain;
  const torch::Tensor features_a = Encode((depth_a - center) * gain), features_b = Encode((depth_b - center) * gain);
  torch::Tensor corr = torch::leaky_relu(correlation_->forward(features_a, features_b), 0.1);
  torch::Tensor x = torch::cat({redirect_->forward(features_a), corr}, 1);
  if (options_.mean_depth_input) {
    const torch::Tensor level = ((center + 1) * gain).expand({x.size(0), 1, x.size(2), x.size(3)});
    x = torch::cat({x, level}, 1);
  }
  x = head_->forward(trunk_->forward(x)).mean({2, 3});  // (N,6)
  const double t = options_.translation_scale_mm, r = options_.rotation_scale_rad;
  const torch::Tensor scale = torch::tensor({t, t, t, r, r, r}, x.options());
  return x * scale;
}

}  // namespace ddvnb
