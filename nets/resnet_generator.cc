#include "nets/resnet_generator.h"

#include "core/error.h"

namespace ddvnb {
namespace nn = torch::nn;

namespace {
nn::InstanceNorm2d Norm(int channels) { return nn::InstanceNorm2d(nn::InstanceNorm2dOptions(channels)); }
nn::Conv2d Conv(int in, int out, int kernel, int stride = 1, int padding = 0) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding).bias(true));
}
}  // namespace

void ResnetGeneratorOptions::Check() const {
  CheckOption(in_channels >= 1, "generator", "in_channels", "must be >= 1", in_channels);
  CheckOption(out_channels >= 1, "generator", "out_channels", "must be >= 1", out_channels);
  CheckOption(ngf >= 1, "generator", "ngf", "must be >= 1", ngf);
  CheckOption(n_blocks >= 0, "generator", "n_blocks", "must be >= 0", n_blocks);
}

std::string ResnetGeneratorOptions::Describe() const {
  return Cat("ResnetGenerator(in=", in_channels, ",out=", out_channels, ",ngf=", ngf, ",blocks=", n_blocks, ")");
}

ResnetBlockImpl::ResnetBlockImpl(int channels) {
  body_ = register_module("body", nn::Sequential(nn::ReflectionPad2d(1), Conv(channels, channels, 3), Norm(channels),
                                                 nn::ReLU(true), nn::ReflectionPad2d(1), Conv(channels, channels, 3),
                                                 Norm(channels)));
}

torch::Tensor ResnetBlockImpl::forward(const torch::Tensor& x) { return x + body_->forward(x); }

ResnetGeneratorImpl::ResnetGeneratorImpl(ResnetGeneratorOptions options) : options_(options) {
  options_.Check();
  const int ngf = options_.ngf;
  nn::Sequential model(nn::ReflectionPad2d(3), Conv(options_.in_channels, ngf, 7), Norm(ngf), nn::ReLU(true));
  for (int i = 0; i < 2; ++i) {
    const int in = ngf << i;
    model->push_back(Conv(in, 2 * in, 3, 2, 1));
    model->push_back(Norm(2 * in));
    model->push_back(nn::ReLU(true));
  }
  for (int i = 0; i < options_.n_blocks; ++i) model->push_back(ResnetBlock(4 * ngf));
  for (int i = 0; i < 2; ++i) {
    const int in = (4 * ngf) >> i;
    model->push_back(nn::ConvTranspose2d(
        nn::ConvTranspose2dOptions(in, in / 2, 3).stride(2).padding(1).output_padding(1).bias(true)));
    model->push_back(Norm(in / 2));
    model->push_back(nn::ReLU(true));
  }
  model->push_back(nn::ReflectionPad2d(3));
  model->push_back(Conv(ngf, options_.out_channels, 7));
  model->push_back(nn::Tanh());
  model_ = register_module("model", model);
  InitNormal(*this);
}

torch::Tensor ResnetGeneratorImpl::forward(const torch::Tensor& x) {
  TORCH_CHECK(x.dim() == 4 && x.size(1) == options_.in_channels, "generator expects (N,", options_.in_channels,
              ",H,W), got ", x.sizes());
  TORCH_CHECK(x.size(2) % 4 == 0 && x.size(3) % 4 == 0, "generator needs sides divisible by 4, got ", x.sizes());
  return model_->forward(x);
}

void InitNormal(torch::nn::Module& module, double stddev) {
  torch::NoGradGuard no_grad;
  for (auto& child : module.modules(/*include_self=*/false)) {  // callable from constructors
    if (auto* conv = child->as<nn::Conv2d>()) {
      conv->weight.normal_(0.0, stddev);
      if (conv->bias.defined()) conv->bias.zero_();
    } else if (auto* deconv = child->as<nn::ConvTranspose2d>()) {
      deconv->weight.normal_(0.0, stddev);
      if (deconv->bias.defined()) deconv->bias.zero_();
    }
  }
}

}  // namespace ddvnb
