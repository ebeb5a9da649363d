#include "sim/depth_renderer.h"

#include "core/error.h"
#include "sim/osmesa_renderer.h"
#include "sim/raycast_renderer.h"

namespace ddvnb {

void CheckSimulatedCamera(const Camera& camera, const std::string& source) {
  if (camera.HasDistortion())
    throw Error(Cat(source, ": the camera has a lens model (distortion_model, k1...), and the simulator renders "
                            "pinhole frames only: give it a camera without distortion"));
}

std::unique_ptr<DepthRenderer> MakeRenderer(const std::string& backend, const TriangleMesh& mesh) {
  if (backend == "raycast") return std::make_unique<RaycastRenderer>(mesh);
  if (backend == "osmesa") return std::make_unique<OsmesaRenderer>(mesh);
  throw Error(Cat("renderer: unknown backend '", backend, "' (raycast or osmesa)"));
}

}  // namespace ddvnb
