#include "nets/cpu_blas.h"

#include <dlfcn.h>

#include <filesystem>

#include "core/error.h"
#include "core/log.h"

namespace ddvnb {
namespace {

void* GlobalSymbol(const char* name) { return dlsym(RTLD_DEFAULT, name); }

std::string LibraryOf(void* symbol) {
  Dl_info info{};
  if (symbol == nullptr || dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) return "";
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::canonical(info.dli_fname, error);
  return error ? std::string(info.dli_fname) : resolved.string();
}

// Debian installs the reference BLAS as .../blas/libblas.so.3 (an alternative beside openblas-*/ and blis-*/).
bool IsDebianReferencePath(const std::string& library) {
  const std::filesystem::path path(library);
  return path.parent_path().filename() == "blas" && path.filename().string().rfind("libblas.so", 0) == 0;
}

}  // namespace

std::string CpuBlas::Describe() const {
  if (library.empty()) return "none exported (LibTorch's own)";
  return Cat(name, " (", library, ")");
}

CpuBlas FindCpuBlas() {
  CpuBlas blas;
  blas.library = LibraryOf(GlobalSymbol("sgemm_"));
  if (blas.library.empty()) return blas;
  if (auto* config = reinterpret_cast<const char* (*)()>(GlobalSymbol("openblas_get_config"))) {
    blas.name = config();
  } else if (auto* version = reinterpret_cast<const char* (*)()>(GlobalSymbol("bli_info_get_version_str"))) {
    blas.name = Cat("BLIS ", version());
  } else if (GlobalSymbol("mkl_get_max_threads") != nullptr) {
    blas.name = "MKL";
  } else if (IsDebianReferencePath(blas.library)) {
    blas.name = "reference";
  } else {
    blas.name = "unknown";
  }
  return blas;
}

std::string SlowBlasWarning(const CpuBlas& blas) {
  if (!blas.IsReference()) return "";
  return Cat("LibTorch calls the reference BLAS (", blas.library, "): the nets run 1.6-2.8x slower than on ",
             "OpenBLAS; apt-get install libopenblas0-openmp (scripts/install-deps.sh does)");
}

void WarnOfSlowCpuBlas() {
  static const bool warned = [] {
    const std::string warning = SlowBlasWarning(FindCpuBlas());
    if (!warning.empty()) LogWarning(warning);
    return true;
  }();
  (void)warned;
}

}  // namespace ddvnb
