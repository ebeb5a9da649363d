#pragma once
// The interface both rendering backends implement: what the camera sees of the airway surface at a pose.
// Depth is camera-space z in mm (not ray length), 0 where no surface lies within [near, far]; a camera with a lens
// is rendered through it (each pixel on the ray its lens gives it: core/lens_rays.h). Renderers never
// depend on face orientation. Const methods are safe to call from several threads at once.
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/parallel.h"
#include "sim/triangle_mesh.h"

namespace ddvnb {

// A geometry buffer: what shading needs besides the pose.
struct SurfaceView {
  cv::Mat1f depth_mm;    // 0 = no surface
  cv::Mat3f normal_cam;  // unit normals in the camera frame, facing the camera; 0 where depth is 0
};

struct RendererOptions {
  // Normals of the vertex normals interpolated at each hit (smooth shading of a faceted surface: a CT mesh's
  // marching-cubes facets do not show), the face's own where they cancel; false: each face's own (flat).
  bool smooth_normals = true;
  // raycast: a BVH built to be refitted (RaycastRenderer::MoveVertices), for an airway that deforms per frame.
  bool deformable = false;
};

class DepthRenderer {
 public:
  virtual ~DepthRenderer() = default;
  virtual cv::Mat1f RenderDepth(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const = 0;
  // The same into `depth`, whose memory is reused when it has the camera's size (registration renders hundreds of
  // maps of one size), its rows shared out over `team` where one is given and the backend can (raycast).
  virtual void RenderDepthInto(const Camera& camera, const Eigen::Isometry3d& world_from_cam, cv::Mat1f* depth,
                               ParallelTeam* team) const {
    *depth = RenderDepth(camera, world_from_cam);
  }
  virtual SurfaceView RenderSurface(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const = 0;
  virtual std::string Name() const = 0;
};

// "raycast" (Embree; fast, thread-safe) or "osmesa" (offscreen OpenGL). Throws Error for another name.
// Error for `deformable` with osmesa.
std::unique_ptr<DepthRenderer> MakeRenderer(const std::string& backend, const TriangleMesh& mesh,
                                            const RendererOptions& options = {});

}  // namespace ddvnb
