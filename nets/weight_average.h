#pragma once
// An exponential moving average of a net's weights (Polyak averaging). A GAN generator wanders from step to
// step; the average over the last ~1 / (1 - decay) steps is steadier than any one of them (train.ema_decay).
#include <torch/torch.h>

namespace ddvnb {

// `to` takes `from`'s parameters and buffers; the two must have the same architecture.
void CopyWeights(const torch::nn::Module& from, torch::nn::Module& to);

// average = decay * average + (1 - decay) * net, parameter by parameter; buffers are copied.
void UpdateWeightAverage(torch::nn::Module& average, const torch::nn::Module& net, double decay);

}  // namespace ddvnb
