#include "sim/depth_renderer.h"

#include "core/error.h"
#include "sim/osmesa_renderer.h"
#include "sim/raycast_renderer.h"

namespace ddvnb {

std::unique_ptr<DepthRenderer> MakeRenderer(const std::string& backend, const TriangleMesh& mesh,
                                            const RendererOptions& options) {
  if (backend == "raycast") return std::make_unique<RaycastRenderer>(mesh, options);
  if (backend == "osmesa") return std::make_unique<OsmesaRenderer>(mesh, options);
  throw Error(Cat("renderer: unknown backend '", backend, "' (raycast or osmesa)"));
}

}  // namespace ddvnb
