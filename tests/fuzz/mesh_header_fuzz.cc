// The header checks that stand before assimp's reader (every --mesh and --airway in PLY or STL).
#include "sim/mesh_io.h"
#include "tests/fuzz/loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ddvnb::fuzz::Run(data, size, [](const std::string& bytes) { ddvnb::CheckPlyHeader(bytes, "fuzz.ply"); });
  return ddvnb::fuzz::Run(data, size, [](const std::string& bytes) { ddvnb::CheckStlHeader(bytes, "fuzz.stl"); });
}
