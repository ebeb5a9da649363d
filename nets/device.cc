#include "nets/device.h"

#include "core/error.h"
#include "nets/cpu_blas.h"

namespace ddvnb {

torch::Device ResolveDevice(const std::string& name, const std::string& context) {
  const bool cpu = name == "cpu" || (name == "auto" && !torch::cuda::is_available());
  if (cpu) {
    WarnOfSlowCpuBlas();
    return torch::kCPU;
  }
  if (name == "auto") return torch::Device(torch::kCUDA, 0);
  const std::string digits = name.rfind("cuda:", 0) == 0 ? name.substr(5) : "0";
  const bool cuda = name == "cuda" || (name.rfind("cuda:", 0) == 0 && !digits.empty() && digits.size() <= 3 &&
                                       digits.find_first_not_of("0123456789") == std::string::npos);
  if (cuda) {
    if (!torch::cuda::is_available())
      throw Error(Cat(context, ": device '", name, "' asked for, but LibTorch sees no CUDA GPU (a CPU build, or no "
                               "GPU): use auto or cpu"));
    const int index = std::stoi(digits);
    const int count = static_cast<int>(torch::cuda::device_count());
    if (index >= count) throw Error(Cat(context, ": device '", name, "' but LibTorch sees ", count, " CUDA GPUs"));
    return torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(index));
  }
  throw Error(Cat(context, ": key 'device' must be auto, cpu, cuda or cuda:N (got '", name, "')"));
}

torch::Device DeviceOfRank(const torch::Device& device, const std::string& configured, int local_rank) {
  if (!device.is_cuda() || configured.rfind("cuda:", 0) == 0) return device;
  const int count = static_cast<int>(torch::cuda::device_count());
  if (local_rank >= count)
    throw Error(Cat("LOCAL_RANK ", local_rank, ": this machine has ", count, " CUDA GPUs (one process a device)"));
  return torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(local_rank));
}

}  // namespace ddvnb
