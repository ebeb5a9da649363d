#pragma once
// `device: auto | cpu | cuda | cuda:N` of the configs: auto picks CUDA when LibTorch was built with it and a GPU is
// present.
#include <string>

#include <torch/torch.h>

namespace ddvnb {

// Error naming `context` and the key for another name, for cuda on a build or machine without a CUDA GPU, and for
// cuda:N beyond the GPUs there are.
torch::Device ResolveDevice(const std::string& name, const std::string& context = "config");

// The device of one rank of a data-parallel run: a CUDA run's rank takes the GPU of its LOCAL_RANK (one process a
// device) unless the config named one; the CPU stays the CPU.
torch::Device DeviceOfRank(const torch::Device& device, const std::string& configured, int local_rank);

}  // namespace ddvnb
