#pragma once
// The FlowNetC-based ego-motion net of DD-VNB: a shared 3-conv encoder on both depth maps, FlowNetC's correlation
// and redirect conv, FlowNetC's later encoder convs, then five conv blocks that regress the 6-vector
// a_from_b = (tx, ty, tz, rx, ry, rz) (mm, rad; DESIGN.md) from PoseNet(z_a, z_b). Depth inputs are normalised
// to [-1, 1] by z_max. `width` scales every channel count (1 = FlowNetC's widths).
//
// Inside the net each pair is centred on its own mean depth and multiplied by `input_gain`: airway depth sits in
// the bottom tenth of [-1, 1], and the uncentred offset swamps the first convs (measured: a handful of pairs then
// overfits ~3x slower and the loss stalls). Differences between the maps, which carry the motion, are kept.
// Centring also removes the depth level that turns an image shift into millimetres of translation;
// `mean_depth_input` gives it back as one constant channel, (centre + 1) x gain = mean depth / 15 mm at the
// defaults, beside the correlation where the trunk turns displacements into motion.
#include <string>

#include <torch/torch.h>

#include "nets/correlation.h"

namespace ddvnb {

struct PoseNetOptions {
  double width = 1.0;
  CorrelationOptions correlation;          // paper: 20 / 2 -> 21x21 displacements
  double translation_scale_mm = 10.0;      // the head's raw outputs are scaled to physical units
  double rotation_scale_rad = 0.2;
  bool batch_norm = false;                 // FlowNetC-BN: batch norm after every conv but the regressor
  double input_gain = 5.0;                 // centred normalised depth x gain: z / 15 mm at z_max 150 mm
  bool mean_depth_input = false;           // the pair's removed mean depth as a trunk input channel
  void Check() const;
  std::string Describe() const;
};

class PoseNetImpl : public torch::nn::Module {
 public:
  explicit PoseNetImpl(PoseNetOptions options);
  // (N,1,H,W) x2, normalised depth -> (N,6) a_from_b; H and W divisible by 64.
  torch::Tensor forward(const torch::Tensor& depth_a, const torch::Tensor& depth_b);
  const PoseNetOptions& options() const { return options_; }

 private:
  torch::Tensor Encode(const torch::Tensor& depth);
  PoseNetOptions options_;
  torch::nn::Sequential encoder_{nullptr};   // conv1..conv3, shared
  Correlation correlation_{nullptr};
  torch::nn::Sequential redirect_{nullptr};  // conv_redir
  torch::nn::Sequential trunk_{nullptr};     // conv3_1 .. conv6_1
  torch::nn::Sequential head_{nullptr};      // five conv blocks -> 6
};
TORCH_MODULE(PoseNet);

}  // namespace ddvnb
