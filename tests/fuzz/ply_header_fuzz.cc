// The PLY header check that stands before assimp's reader (every --mesh and --airway in PLY).
#include "sim/mesh_io.h"
#include "tests/fuzz/loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return ddvnb::fuzz::Run(data, size, [](const std::string& text) { ddvnb::CheckPlyHeader(text, "fuzz.ply"); });
}
