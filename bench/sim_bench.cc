// Simulator benchmarks: depth rendering of both backends at registration (64x64) and network (256x256) sizes on a
// full-size generated airway, one thread, camera inside the lumen along a planned path; and the shading of one
// realistic frame. Scene 0 is simplified to 0.005 mm (>= 100k triangles), scene 1 is the raw marching-tetrahedra
// surface at 0.5 mm (~1.4 M triangles). And the import of a CT-like airway surface (repair and centreline), and a
// breathing airway's frame (the body's vertices, the BVH refitted, depth and normals rendered) and a frame's
// artefacts.
#include <benchmark/benchmark.h>

#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "sim/body_motion.h"
#include "sim/camera_path.h"
#include "sim/centerline_extractor.h"
#include "sim/ct_like_surface.h"
#include "sim/frame_artefacts.h"
#include "sim/frame_shader.h"
#include "sim/mesh_repair.h"
#include "sim/osmesa_renderer.h"
#include "sim/raycast_renderer.h"

namespace ddvnb {
namespace {

struct Scene {
  AirwayTree tree;
  TriangleMesh mesh;
  Trajectory poses;
  explicit Scene(double simplify_error_mm) {
    tree = GenerateAirwayTree(AirwayGeneratorOptions(), 1);
    AirwayMesherOptions mesher;
    mesher.simplify_error_mm = simplify_error_mm;
    mesh = MeshAirway(tree, mesher);
    PathOptions path;
    path.frames = 600;
    poses = PlanPath(tree, path, 1);
  }
};

const Scene& GetScene(int which = 0) {
  static const Scene simplified(0.005), dense(0.0);
  return which == 0 ? simplified : dense;
}

Camera BenchCamera(int size) {
  Camera camera;
  camera.width = camera.height = size;
  camera.fx = camera.fy = size * 163.3 / 400;  // the default bronchoscope, ~120 deg diagonal
  camera.cx = camera.cy = (size - 1) / 2.0;
  camera.far_mm = 200;
  return camera;
}

template <typename Renderer>
void BM_RenderDepth(benchmark::State& state) {
  const Scene& scene = GetScene(int(state.range(1)));
  const Renderer renderer(scene.mesh);
  const Camera camera = BenchCamera(int(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.RenderDepth(camera, scene.poses[i].world_from_cam));
    i = (i + 37) % scene.poses.size();
  }
  state.counters["triangles"] = double(scene.mesh.faces.size());
  state.SetItemsProcessed(state.iterations());
}
// Args: image size, scene (0 simplified, 1 dense).
BENCHMARK_TEMPLATE(BM_RenderDepth, RaycastRenderer)
    ->ArgsProduct({{64, 128, 256}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_RenderDepth, OsmesaRenderer)->ArgsProduct({{64, 256}, {0, 1}})->Unit(benchmark::kMillisecond);

// A frame of a breathing airway at 256x256 as `ddvnb-sim render --rgb --breathing` renders it: the body's vertices
// at the frame's time, the BVH refitted (arg 1) or not (arg 0: the deformable scene's traversal alone), depth and
// normals. Scene 0, the static deformation and breathing of the mismatch protocol.
void BM_RenderBreathingFrame(benchmark::State& state) {
  const Scene& scene = GetScene();
  BodyMotionOptions options;
  options.static_rms_mm = 2;
  options.breathing_mm = 5;
  const BodyMotion body(scene.mesh, scene.tree, options);
  RendererOptions deformable;
  deformable.deformable = true;
  RaycastRenderer renderer(scene.mesh, deformable);
  const Camera camera = BenchCamera(256);
  std::vector<Eigen::Vector3f> vertices;
  body.BodyVertices(0, &vertices);
  renderer.MoveVertices(vertices);
  size_t i = 0;
  for (auto _ : state) {
    const StampedPose& pose = scene.poses[i];
    if (state.range(0)) {
      body.BodyVertices(pose.timestamp_s, &vertices);
      renderer.MoveVertices(vertices);
    }
    benchmark::DoNotOptimize(renderer.RenderSurface(camera, body.BodyPose(pose.world_from_cam, pose.timestamp_s)));
    i = (i + 37) % scene.poses.size();
  }
  state.counters["triangles"] = double(scene.mesh.faces.size());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderBreathingFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The artefacts of the mismatch protocol (ArtefactOptions::Typical(), an occluder and an exposure jump on every
// frame) on a shaded 256x256 frame of the scene, the camera moving as along the path.
void BM_ApplyArtefacts(benchmark::State& state) {
  const Scene& scene = GetScene();
  static const RaycastRenderer renderer(scene.mesh);
  const Camera camera = BenchCamera(256);
  const StampedPose& pose = scene.poses[100];
  const SurfaceView surface = renderer.RenderSurface(camera, pose.world_from_cam);
  const Material material = DrawMaterial("patient", 1);
  const cv::Mat3b frame = ShadeFrame(surface, camera, pose.world_from_cam, material, RingedSegments(scene.tree), 0);
  const Eigen::Isometry3d cam_from_previous = pose.world_from_cam.inverse() * scene.poses[99].world_from_cam;
  FrameArtefacts events;
  events.occluders.push_back(Occluder());
  events.gain = 1.4;
  for (auto _ : state)
    benchmark::DoNotOptimize(ApplyArtefacts(frame, surface.depth_mm, camera, cam_from_previous,
                                            ArtefactOptions::Typical(), events, 0));
}
BENCHMARK(BM_ApplyArtefacts)->Unit(benchmark::kMillisecond);

void BM_ShadeFrame(benchmark::State& state) {
  const Scene& scene = GetScene();
  static const RaycastRenderer renderer(scene.mesh);
  const Camera camera = BenchCamera(int(state.range(0)));
  const SurfaceView surface = renderer.RenderSurface(camera, scene.poses[100].world_from_cam);
  const Material material = DrawMaterial("patient", 1);
  const auto rings = RingedSegments(scene.tree);
  for (auto _ : state)
    benchmark::DoNotOptimize(ShadeFrame(surface, camera, scene.poses[100].world_from_cam, material, rings, 0));
}
BENCHMARK(BM_ShadeFrame)->Arg(256)->Unit(benchmark::kMillisecond);

// Importing a CT airway: the full-size airway as a segmentation gives it (0.5 mm voxels, not decimated: >= 200k
// triangles), repaired and its centreline extracted, as `ddvnb-sim airway --mesh` does.
void BM_ImportAirway(benchmark::State& state) {
  const Scene& scene = GetScene();
  CtLikeSurfaceOptions ct;
  ct.voxel_mm = 0.5;
  ct.simplify_error_mm = 0;
  const TriangleMesh surface =
      CtLikeSurface(scene.mesh, scene.tree.branches[0].start_mm, scene.tree.branches[0].Direction(), ct, 1);
  for (auto _ : state) {
    TriangleMesh mesh = surface;
    RepairMesh(&mesh, MeshRepairOptions(), "bench");
    CenterlineExtractionSummary summary;
    benchmark::DoNotOptimize(ExtractCenterline(mesh, CenterlineExtractionOptions(), "bench", &summary));
    state.counters["branches"] = summary.branches;
  }
  state.counters["triangles"] = double(surface.faces.size());
}
BENCHMARK(BM_ImportAirway)->Iterations(3)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace ddvnb

BENCHMARK_MAIN();
