// A surface's way through the CT import: read (PLY), repaired, and, where it is small enough to voxelise in a
// moment, its centreline extracted (`ddvnb-sim airway --mesh`).
#include "sim/centerline_extractor.h"
#include "sim/mesh_io.h"
#include "sim/mesh_repair.h"
#include "tests/fuzz/loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return ddvnb::fuzz::Run(data, size, [](const std::string& bytes) {
    ddvnb::TriangleMesh mesh = ddvnb::ParsePly(bytes, "fuzz.ply");
    ddvnb::RepairMesh(&mesh, ddvnb::MeshRepairOptions(), "fuzz.ply");
    if (!(mesh.Bounds().sizes().maxCoeff() <= 60)) return;  // bigger grids are the benchmark's, not the fuzzer's
    ddvnb::CenterlineExtractionOptions options;
    options.voxel_mm = 1;
    ddvnb::ExtractCenterline(mesh, options, "fuzz.ply");
  });
}
