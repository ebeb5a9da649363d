#pragma once
// CycleGAN's PatchGAN discriminator: 4x4 convolutions, stride 2 then 1, instance norm, LeakyReLU(0.2); with
// n_layers = 3 each output sees a 70x70 patch. D_depth (1 channel in) and D_image (3 channels in).
#include <string>

#include <torch/torch.h>

namespace ddvnb {

struct PatchDiscriminatorOptions {
  int in_channels = 3;
  int ndf = 64;
  int n_layers = 3;
  void Check() const;
  std::string Describe() const;
  // Side of the input patch one output sees (70 for n_layers = 3).
  int ReceptiveField() const;
};

class PatchDiscriminatorImpl : public torch::nn::Module {
 public:
  explicit PatchDiscriminatorImpl(PatchDiscriminatorOptions options);
  torch::Tensor forward(const torch::Tensor& x);  // (N,in,H,W) -> (N,1,H',W') raw scores (LSGAN)
  const PatchDiscriminatorOptions& options() const { return options_; }

 private:
  PatchDiscriminatorOptions options_;
  torch::nn::Sequential model_{nullptr};
};
TORCH_MODULE(PatchDiscriminator);

}  // namespace ddvnb
