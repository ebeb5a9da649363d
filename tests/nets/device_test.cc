#include "nets/device.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(Device, NamesResolveOrAreErrorsNamingTheConfig) {
  EXPECT_EQ(ResolveDevice("cpu", "c.yaml"), torch::Device(torch::kCPU));
  EXPECT_EQ(ResolveDevice("auto", "c.yaml").is_cuda(), torch::cuda::is_available());
  for (const char* bad : {"gpu", "cuda:x", "cuda:", "cuda:-1", "CPU"})
    EXPECT_ERROR_MENTIONS(ResolveDevice(bad, "c.yaml"), "c.yaml", "device", "cuda:N", bad);
  if (torch::cuda::is_available()) {
    EXPECT_EQ(ResolveDevice("cuda:0", "c.yaml"), torch::Device(torch::kCUDA, 0));
    EXPECT_ERROR_MENTIONS(ResolveDevice("cuda:99", "c.yaml"), "c.yaml", "cuda:99", "GPUs");
  } else {  // a CPU build: cuda is one line, never a silent CPU run
    for (const char* name : {"cuda", "cuda:0", "cuda:1"})
      EXPECT_ERROR_MENTIONS(ResolveDevice(name, "c.yaml"), "c.yaml", name, "no CUDA");
  }
}

TEST(Device, ARankTakesTheGpuOfItsLocalRankUnlessOneIsNamed) {
  EXPECT_EQ(DeviceOfRank(torch::kCPU, "auto", 3), torch::Device(torch::kCPU));
  if (!torch::cuda::is_available()) GTEST_SKIP() << "no CUDA GPU here: the CUDA branch is checked where one is";
  EXPECT_EQ(DeviceOfRank(torch::Device(torch::kCUDA, 0), "cuda:0", 0), torch::Device(torch::kCUDA, 0));
  if (torch::cuda::device_count() > 1) {
    EXPECT_EQ(DeviceOfRank(torch::Device(torch::kCUDA, 0), "auto", 1), torch::Device(torch::kCUDA, 1));
  }
}

}  // namespace
}  // namespace ddvnb
