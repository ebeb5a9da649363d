#pragma once
// CycleGAN's ResNet generator: reflection padding, 7x7 stem, two stride-2 downsamplings, N residual blocks, two
// transposed-conv upsamplings, 7x7 head, tanh; instance norm; N(0, 0.02) initialisation. G_depth maps RGB to
// 1-channel depth, G_image maps depth to RGB; both live in [-1, 1]. Fully convolutional (sides divisible by 4).
#include <string>

#include <torch/torch.h>

namespace ddvnb {

struct ResnetGeneratorOptions {
  int in_channels = 3;
  int out_channels = 1;
  int ngf = 64;        // filters of the first layer
  int n_blocks = 9;    // residual blocks at 1/4 resolution
  void Check() const;
  std::string Describe() const;  // the architecture, as checkpoints record it
};

class ResnetBlockImpl : public torch::nn::Module {
 public:
  explicit ResnetBlockImpl(int channels);
  torch::Tensor forward(const torch::Tensor& x);  // (N,C,H,W) -> (N,C,H,W)

 private:
  torch::nn::Sequential body_{nullptr};  // pad, conv, norm, relu, pad, conv, norm
};
TORCH_MODULE(ResnetBlock);

class ResnetGeneratorImpl : public torch::nn::Module {
 public:
  explicit ResnetGeneratorImpl(ResnetGeneratorOptions options);
  torch::Tensor forward(const torch::Tensor& x);  // (N,in,H,W) in [-1,1] -> (N,out,H,W) in [-1,1]
  const ResnetGeneratorOptions& options() const { return options_; }

 private:
  ResnetGeneratorOptions options_;
  torch::nn::Sequential model_{nullptr};
};
TORCH_MODULE(ResnetGenerator);

// N(0, 0.02) for conv weights, zero biases: CycleGAN's "normal" initialisation.
void InitNormal(torch::nn::Module& module, double stddev = 0.02);

}  // namespace ddvnb
