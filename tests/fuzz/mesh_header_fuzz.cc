// The PLY reader (header check and data) and the STL header check that stands before assimp's reader (every
// --mesh and --airway).
#include "sim/mesh_io.h"
#include "tests/fuzz/loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ddvnb::fuzz::Run(data, size, [](const std::string& bytes) { ddvnb::ParsePly(bytes, "fuzz.ply"); });
  return ddvnb::fuzz::Run(data, size, [](const std::string& bytes) { ddvnb::CheckStlHeader(bytes, "fuzz.stl"); });
}
