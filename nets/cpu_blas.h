#pragma once
// Which BLAS LibTorch's CPU kernels call. Part of its convolutions (the transposed ones among them) go through
// sgemm_, and Debian's default libblas3 is the reference implementation (plain loops): on it the lite nets run
// 1.6-2.8x slower than on OpenBLAS (docs/performance.md). A LibTorch that carries its own MKL exports no sgemm_
// and is fine.
#include <string>

namespace ddvnb {

struct CpuBlas {
  std::string library;     // the shared object that provides sgemm_, links resolved; "" where none is exported
  std::string name;        // "OpenBLAS 0.3.21 ...", "BLIS ...", "MKL", "reference", "unknown", "" (none)
  bool IsReference() const { return name == "reference"; }  // Debian's reference BLAS (libblas3)
  std::string Describe() const;  // "name (library)", or "none exported (LibTorch's own)"
};

// The BLAS of this process, found by the symbols it exports.
CpuBlas FindCpuBlas();

// One line for the log where the BLAS slows the nets down and says how to mend it; "" where there is nothing to say.
std::string SlowBlasWarning(const CpuBlas& blas);

// Logs SlowBlasWarning(FindCpuBlas()) as a warning, once a process, where there is one: ResolveDevice calls it
// when the nets are to run on the CPU.
void WarnOfSlowCpuBlas();

}  // namespace ddvnb
