#pragma once
// CycleGAN's losses as DD-VNB uses them: LSGAN adversarial terms, L1 cycle and identity terms, and the one
// identity rule across 1 and 3 channels: G_depth(repeat(z, 3)) vs z, G_image(grey(x)) vs x. Images and depth live
// in [-1, 1]; the identity weight is absolute (CycleGAN's 0.5 x lambda_cyc already applied), never rescaled here.
#include <torch/torch.h>

namespace ddvnb {

// Generator side: mean (D(fake) - 1)^2.
torch::Tensor LsganGeneratorLoss(const torch::Tensor& fake_scores);
// Discriminator side: 0.5 (mean (D(real) - 1)^2 + mean D(fake)^2); fake scores of detached fakes.
torch::Tensor LsganDiscriminatorLoss(const torch::Tensor& real_scores, const torch::Tensor& fake_scores);

torch::Tensor L1Loss(const torch::Tensor& a, const torch::Tensor& b);

// (N,1,H,W) depth -> (N,3,H,W) input for G_depth's identity term.
torch::Tensor DepthAsImage(const torch::Tensor& depth);
// (N,3,H,W) RGB in [-1, 1] -> (N,1,H,W) luma (Rec. 601) for G_image's identity term.
torch::Tensor ImageAsDepth(const torch::Tensor& rgb);

}  // namespace ddvnb
