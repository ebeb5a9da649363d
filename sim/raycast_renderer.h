#pragma once
// The fast depth backend: Embree 3 ray casting of one primary ray per pixel, in coherent 16-ray packets.
// Registration renders hundreds of depth maps a second through it; one instance serves any number of threads.
#include "sim/depth_renderer.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace ddvnb {

class RaycastRenderer : public DepthRenderer {
 public:
  explicit RaycastRenderer(const TriangleMesh& mesh);
  ~RaycastRenderer() override;
  RaycastRenderer(const RaycastRenderer&) = delete;
  RaycastRenderer& operator=(const RaycastRenderer&) = delete;

  cv::Mat1f RenderDepth(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const override;
  SurfaceView RenderSurface(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const override;
  std::string Name() const override { return "raycast"; }

 private:
  template <bool kWithNormals>
  void Render(const Camera& camera, const Eigen::Isometry3d& world_from_cam, cv::Mat1f* depth,
              cv::Mat3f* normals) const;
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* scene_ = nullptr;
};

}  // namespace ddvnb
