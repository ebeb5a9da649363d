#include "nets/cpu_blas.h"

#include <dlfcn.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

// The file mapped at `address` by /proc/self/maps: a second way to find where sgemm_ lives.
std::string MappedFileAt(const void* address) {
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    std::istringstream fields(line);
    std::string range, perms, offset, device, inode, path;
    fields >> range >> perms >> offset >> device >> inode >> path;
    const std::size_t dash = range.find('-');
    const std::uintptr_t begin = std::stoull(range.substr(0, dash), nullptr, 16);
    const std::uintptr_t end = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (at >= begin && at < end) return path.empty() ? "" : std::filesystem::canonical(path).string();
  }
  return "";
}

TEST(CpuBlas, FindsTheLibraryThatProvidesSgemm) {
  const CpuBlas blas = FindCpuBlas();
  void* sgemm = dlsym(RTLD_DEFAULT, "sgemm_");
  if (sgemm == nullptr) {
    EXPECT_EQ(blas.library, "");
    EXPECT_EQ(blas.Describe(), "none exported (LibTorch's own)");
    GTEST_SKIP() << "this LibTorch exports no sgemm_ (it carries its own BLAS)";
  }
  EXPECT_EQ(blas.library, MappedFileAt(sgemm));
  EXPECT_FALSE(blas.name.empty());
  EXPECT_NE(blas.Describe().find(blas.library), std::string::npos);
  if (dlsym(RTLD_DEFAULT, "openblas_get_config") != nullptr) {
    EXPECT_EQ(blas.name.rfind("OpenBLAS", 0), 0u) << blas.name;
  }
}

// scripts/install-deps.sh installs OpenBLAS for LibTorch; the figures in docs/performance.md are measured on it.
TEST(CpuBlas, TheInstalledBlasIsNotTheReferenceLoops) {
  const CpuBlas blas = FindCpuBlas();
  EXPECT_FALSE(blas.IsReference()) << blas.Describe() << ": " << SlowBlasWarning(blas);
}

TEST(CpuBlas, OnlyTheReferenceBlasIsWarnedOf) {
  CpuBlas reference{"/usr/lib/x86_64-linux-gnu/blas/libblas.so.3.11.0", "reference"};
  const std::string warning = SlowBlasWarning(reference);
  EXPECT_NE(warning.find(reference.library), std::string::npos) << warning;
  EXPECT_NE(warning.find("libopenblas0-openmp"), std::string::npos) << warning;
  EXPECT_EQ(warning.find('\n'), std::string::npos);
  EXPECT_EQ(SlowBlasWarning({"/usr/lib/x86_64-linux-gnu/openblas-openmp/libblas.so.3", "OpenBLAS 0.3.21"}), "");
  EXPECT_EQ(SlowBlasWarning({}), "");
}

}  // namespace
}  // namespace ddvnb
