#pragma once
// The OpenGL backend: OSMesa (llvmpipe) offscreen rendering into a float framebuffer whose fragment shader writes
// the exact camera-space z and the camera-frame normal (not a raw z-buffer). The projection is built from K with
// pixel centres at integer coordinates. Calls are serialised on one context (GL contexts are per thread). A camera
// with a lens is rendered as a pinhole of the same focal length wide enough for all its rays, each pixel then taking
// what lies on its ray (core/lens_rays.h; nearest: depth and normals are not blended across an edge).
#include <memory>
#include <mutex>

#include "sim/depth_renderer.h"

namespace ddvnb {

class OsmesaRenderer : public DepthRenderer {
 public:
  // Error for options.deformable (the vertex buffer is uploaded once).
  explicit OsmesaRenderer(const TriangleMesh& mesh, const RendererOptions& options = {});
  ~OsmesaRenderer() override;

  cv::Mat1f RenderDepth(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const override;
  SurfaceView RenderSurface(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const override;
  std::string Name() const override { return "osmesa"; }

  // The clip-from-camera matrix for K (OpenCV camera frame, GL window row r = image row v = r).
  static Eigen::Matrix4f Projection(const Camera& camera);

 private:
  SurfaceView RenderPinhole(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const;

  struct Context;
  std::unique_ptr<Context> context_;
  mutable std::mutex mutex_;
};

}  // namespace ddvnb
