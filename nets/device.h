#pragma once
// `device: auto | cpu | cuda` of the configs: auto picks CUDA when LibTorch was built with it and a GPU is present.
#include <string>

#include <torch/torch.h>

#include "core/error.h"

namespace ddvnb {

inline torch::Device ResolveDevice(const std::string& name, const std::string& context = "config") {
  if (name == "cpu") return torch::kCPU;
  if (name == "cuda" || name == "auto") {
    if (torch::cuda::is_available()) return torch::kCUDA;
    if (name == "cuda") throw Error(Cat(context, ": device 'cuda' asked for, but LibTorch sees no CUDA GPU"));
    return torch::kCPU;
  }
  throw Error(Cat(context, ": key 'device' must be auto, cpu or cuda (got '", name, "')"));
}

}  // namespace ddvnb
