#include "nets/patch_discriminator.h"

#include "core/error.h"
#include "nets/resnet_generator.h"

namespace ddvnb {
namespace nn = torch::nn;

void PatchDiscriminatorOptions::Check() const {
  CheckOption(in_channels >= 1, "discriminator", "in_channels", "must be >= 1", in_channels);
  CheckOption(ndf >= 1, "discriminator", "ndf", "must be >= 1", ndf);
  CheckOption(n_layers >= 1 && n_layers <= 6, "discriminator", "n_layers", "must be in [1, 6]", n_layers);
}

std::string PatchDiscriminatorOptions::Describe() const {
  return Cat("PatchDiscriminator(in=", in_channels, ",ndf=", ndf, ",layers=", n_layers, ")");
}

int PatchDiscriminatorOptions::ReceptiveField() const {
  // Backwards from one output: two stride-1 4x4 convs, then n_layers stride-2 4x4 convs.
  int field = 1;
  field = (field - 1) * 1 + 4;
  field = (field - 1) * 1 + 4;
  for (int i = 0; i < n_layers; ++i) field = (field - 1) * 2 + 4;
  return field;
}

PatchDiscriminatorImpl::PatchDiscriminatorImpl(PatchDiscriminatorOptions options) : options_(options) {
  options_.Check();
  const auto conv = [](int in, int out, int stride) {
    return nn::Conv2d(nn::Conv2dOptions(in, out, 4).stride(stride).padding(1).bias(true));
  };
  const auto lrelu = [] { return nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2).inplace(true)); };
  nn::Sequential model(conv(options_.in_channels, options_.ndf, 2), lrelu());
  int channels = options_.ndf;
  for (int n = 1; n <= options_.n_layers; ++n) {
    const int next = options_.ndf * std::min(1 << n, 8);
    model->push_back(conv(channels, next, n < options_.n_layers ? 2 : 1));
    model->push_back(nn::InstanceNorm2d(nn::InstanceNorm2dOptions(next)));
    model->push_back(lrelu());
    channels = next;
  }
  model->push_back(conv(channels, 1, 1));
  model_ = register_module("model", model);
  InitNormal(*this);
}

torch::Tensor PatchDiscriminatorImpl::forward(const torch::Tensor& x) {
  TORCH_CHECK(x.dim() == 4 && x.size(1) == options_.in_channels, "discriminator expects (N,", options_.in_channels,
              ",H,W), got ", x.sizes());
  return model_->forward(x);
}

}  // namespace ddvnb
