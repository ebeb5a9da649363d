#include "sim/sequence_scene.h"

#include "core/error.h"
#include "sim/raycast_renderer.h"

namespace ddvnb {

SequenceScene::SequenceScene(const DepthRenderer& renderer) : rigid_(&renderer) {}

SequenceScene::SequenceScene(const BodyMotion& body, const std::string& backend, const RendererOptions& options)
    : body_(&body), breathing_options_(options) {
  breathing_options_.deformable = true;
  if (!body.options().Breathing()) {
    static_body_ = MakeRenderer(backend, body.BodyMesh(0), options);
    return;
  }
  if (backend != "raycast")
    throw Error(Cat("breathing renders with the raycast backend only (it refits the BVH each frame), not ", backend));
}

SequenceScene::~SequenceScene() = default;

std::unique_ptr<SequenceScene> SequenceScene::Make(const TriangleMesh& mesh, const AirwayTree& tree,
                                                   const BodyMotionOptions& motion, const std::string& backend,
                                                   const RendererOptions& options) {
  std::unique_ptr<SequenceScene> scene;
  if (motion.Active()) {
    auto body = std::make_unique<BodyMotion>(mesh, tree, motion);
    scene = std::make_unique<SequenceScene>(*body, backend, options);
    scene->owned_body_ = std::move(body);
  } else {
    auto renderer = MakeRenderer(backend, mesh, options);
    scene = std::make_unique<SequenceScene>(*renderer);
    scene->owned_renderer_ = std::move(renderer);
  }
  return scene;
}

Eigen::Isometry3d SequenceScene::ScenePose(const StampedPose& pose) const {
  return body_ ? body_->BodyPose(pose.world_from_cam, pose.timestamp_s) : pose.world_from_cam;
}

namespace {
SurfaceView RenderWith(const DepthRenderer& renderer, const Camera& camera, const Eigen::Isometry3d& world_from_cam,
                       bool with_normals) {
  if (with_normals) return renderer.RenderSurface(camera, world_from_cam);
  SurfaceView view;
  view.depth_mm = renderer.RenderDepth(camera, world_from_cam);
  return view;
}
}  // namespace

SurfaceView SequenceScene::Render(const Camera& camera, const StampedPose& pose, bool with_normals) const {
  const Eigen::Isometry3d world_from_cam = ScenePose(pose);
  if (rigid_) return RenderWith(*rigid_, camera, world_from_cam, with_normals);
  if (static_body_) return RenderWith(*static_body_, camera, world_from_cam, with_normals);
  std::unique_ptr<RaycastRenderer> renderer;
  {
    std::lock_guard<std::mutex> lock(idle_mutex_);
    if (!idle_.empty()) {
      renderer = std::move(idle_.back());
      idle_.pop_back();
    }
  }
  if (!renderer) renderer = std::make_unique<RaycastRenderer>(body_->model(), breathing_options_);
  thread_local std::vector<Eigen::Vector3f> vertices;
  body_->BodyVertices(pose.timestamp_s, &vertices);
  renderer->MoveVertices(vertices);
  SurfaceView view = RenderWith(*renderer, camera, world_from_cam, with_normals);
  std::lock_guard<std::mutex> lock(idle_mutex_);
  idle_.push_back(std::move(renderer));
  return view;
}

}  // namespace ddvnb
