#pragma once
// The fast depth backend: Embree 3 ray casting of one primary ray per pixel, in coherent 16-ray packets.
// Registration renders hundreds of depth maps a second through it; one instance serves any number of threads.
#include "sim/depth_renderer.h"

struct RTCDeviceTy;
struct RTCSceneTy;
struct RTCGeometryTy;

namespace ddvnb {

class RaycastRenderer : public DepthRenderer {
 public:
  // A deformable renderer's scene is built for refitting (a two-level BVH, lower quality than the static one's).
  explicit RaycastRenderer(const TriangleMesh& mesh, const RendererOptions& options = {});
  ~RaycastRenderer() override;
  RaycastRenderer(const RaycastRenderer&) = delete;
  RaycastRenderer& operator=(const RaycastRenderer&) = delete;

  cv::Mat1f RenderDepth(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const override;
  void RenderDepthInto(const Camera& camera, const Eigen::Isometry3d& world_from_cam, cv::Mat1f* depth,
                       ParallelTeam* team) const override;
  SurfaceView RenderSurface(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const override;
  std::string Name() const override { return "raycast"; }

  // Of a deformable renderer: moves the mesh's vertices (as many as it has; the faces stay) and refits the BVH
  // rather than rebuilding it, for an airway that deforms from frame to frame. Not while another thread renders
  // through this instance.
  void MoveVertices(const std::vector<Eigen::Vector3f>& vertices);

 private:
  template <bool kWithNormals>
  void Render(const Camera& camera, const Eigen::Isometry3d& world_from_cam, cv::Mat1f* depth, cv::Mat3f* normals,
              ParallelTeam* team) const;
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* scene_ = nullptr;
  RTCGeometryTy* geometry_ = nullptr;  // held by a deformable renderer only
  size_t vertex_count_ = 0;
  bool smooth_normals_ = false;
  TriangleMesh shape_;                           // the faces and the vertices now (smooth normals)
  std::vector<Eigen::Vector3f> vertex_normals_;  // smooth normals only
};

}  // namespace ddvnb
