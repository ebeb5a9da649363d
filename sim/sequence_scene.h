#pragma once
// What a sequence's frames are rendered from: the model's airway itself, or the body's (CT-to-body mismatch,
// sim/body_motion.h): the static deformation rendered by one renderer, breathing by raycast renderers whose BVH
// is refitted to each frame's vertices (built once per thread, never rebuilt).
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/trajectory_io.h"
#include "sim/body_motion.h"
#include "sim/depth_renderer.h"

namespace ddvnb {

class RaycastRenderer;

class SequenceScene {
 public:
  // The rigid airway: `renderer`'s mesh at every frame.
  explicit SequenceScene(const DepthRenderer& renderer);
  // The body's airway; `backend` and `options` as MakeRenderer's. Error for breathing with another backend than
  // raycast.
  SequenceScene(const BodyMotion& body, const std::string& backend, const RendererOptions& options = {});
  ~SequenceScene();
  // The frames' airway for `mesh`: the model itself (a renderer of `backend`), or its body when `motion` is
  // Active(); the scene owns what it renders with.
  static std::unique_ptr<SequenceScene> Make(const TriangleMesh& mesh, const AirwayTree& tree,
                                             const BodyMotionOptions& motion, const std::string& backend,
                                             const RendererOptions& options);

  const BodyMotion* body() const { return body_; }
  // Where the scope is in the scene at the pose's time: the pose itself, or carried by the body.
  Eigen::Isometry3d ScenePose(const StampedPose& pose) const;
  // What the camera sees at the pose (normals too when asked). Safe from several threads at once.
  SurfaceView Render(const Camera& camera, const StampedPose& pose, bool with_normals) const;

 private:
  std::unique_ptr<DepthRenderer> owned_renderer_;  // Make's
  std::unique_ptr<BodyMotion> owned_body_;
  const DepthRenderer* rigid_ = nullptr;
  const BodyMotion* body_ = nullptr;
  RendererOptions breathing_options_;           // of the refitted renderers
  std::unique_ptr<DepthRenderer> static_body_;  // the body when it does not breathe
  // Breathing: renderers not in use, each refitted to the frame it renders next.
  mutable std::mutex idle_mutex_;
  mutable std::vector<std::unique_ptr<RaycastRenderer>> idle_;
};

}  // namespace ddvnb
