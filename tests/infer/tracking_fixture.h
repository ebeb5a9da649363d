#pragma once
// A small simulated case for the localisation tests: a generated airway, a bronchoscope path through it and the
// true depth along the path at 64x64, from near the carina into a main bronchus.
#include <map>
#include <memory>

#include "infer/tracker.h"
#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "sim/camera_path.h"
#include "sim/frame_shader.h"
#include "sim/raycast_renderer.h"

namespace ddvnb::testing {

class MemoryDepthSource : public DepthSource {
 public:
  MemoryDepthSource(std::vector<cv::Mat1f> depth, Camera camera) : depth_(std::move(depth)), camera_(camera) {}
  int Frames() const override { return static_cast<int>(depth_.size()); }
  cv::Mat1f Depth(int index) override { return depth_.at(index); }
  const Camera& DepthCamera() const override { return camera_; }

 private:
  std::vector<cv::Mat1f> depth_;
  Camera camera_;
};

// Another source's depth, counting how often each frame is asked for.
class CountingDepthSource : public DepthSource {
 public:
  explicit CountingDepthSource(DepthSource& source) : source_(source) {}
  int Frames() const override { return source_.Frames(); }
  cv::Mat1f Depth(int index) override {
    ++asked[index];
    return source_.Depth(index);
  }
  const Camera& DepthCamera() const override { return source_.DepthCamera(); }
  std::map<int, int> asked;  // frame -> calls

 private:
  DepthSource& source_;
};

struct TrackingCase {
  AirwayTree tree;
  TriangleMesh mesh;
  std::unique_ptr<RaycastRenderer> renderer;
  Camera camera;
  Trajectory truth;
  std::vector<cv::Mat1f> depth;

  explicit TrackingCase(int frames, uint64_t seed = 3) {
    AirwayGeneratorOptions generator;
    generator.max_generation = 4;
    tree = GenerateAirwayTree(generator, seed);
    AirwayMesherOptions mesher;
    mesher.voxel_mm = 1.0;
    mesh = MeshAirway(tree, mesher);
    renderer = std::make_unique<RaycastRenderer>(mesh);
    camera.width = camera.height = 64;
    camera.fx = camera.fy = 64 * 163.3 / 400;
    camera.cx = camera.cy = 31.5;
    camera.far_mm = 200;
    PathOptions path;
    path.frames = frames;
    path.speed_min_mm_s = 10;
    path.speed_max_mm_s = 15;
    // Start 35 mm above the carina: a straight trachea is a cylinder, whose depth says nothing about roll or the
    // position along its axis; the bifurcation ahead does.
    path.start_depth_mm = tree.branches[0].Length() - 35;
    path.pause_probability = 0;
    truth = PlanPath(tree, path, seed);
    for (const StampedPose& pose : truth) depth.push_back(renderer->RenderDepth(camera, pose.world_from_cam));
  }
  MemoryDepthSource Source() const { return MemoryDepthSource(depth, camera); }
};

// Frames (by default patient-style, the material of case seed 5) and the true depth along a case's path, seen by
// `camera`.
struct TexturedSequence {
  std::vector<cv::Mat3b> frames;
  std::vector<cv::Mat1f> depth;
};
inline TexturedSequence RenderTexturedSequence(const TrackingCase& scene, const Camera& camera,
                                               const Material& material = DrawMaterial("patient", 5)) {
  const std::vector<RingedSegment> rings = RingedSegments(scene.tree);
  TexturedSequence sequence;
  for (size_t i = 0; i < scene.truth.size(); ++i) {
    const SurfaceView view = scene.renderer->RenderSurface(camera, scene.truth[i].world_from_cam);
    sequence.frames.push_back(ShadeFrame(view, camera, scene.truth[i].world_from_cam, material, rings, i));
    sequence.depth.push_back(view.depth_mm);
  }
  return sequence;
}

inline double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace ddvnb::testing
