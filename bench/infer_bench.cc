// Localisation benchmarks, lite profile: masked NCC, the trachea's back from a frame's rings, one registration
// (64x64, true depth, 3 mm / 5 deg from the truth; comparing depth, the paper's, or log depth, the flow config's),
// one flow ego-motion estimate (128x128 patient-style frames, true depth, loops of 10 frames), and the tracker's
// output rate in the realtime schedule (er, m = 10, frames as fast as they can be processed) with true depth and the
// ego-motion net's lite architecture (untrained weights: the cost, not the accuracy).
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/config.h"
#include "core/depth_metrics.h"
#include "core/se3.h"
#include "infer/flow_ego_motion.h"
#include "infer/posterior_wall.h"
#include "infer/sources.h"
#include "nets/cpu_blas.h"
#include "nets/depth_prediction.h"
#include "nets/net_config.h"
#include "nets/trained_models.h"
#include <opencv2/imgproc.hpp>

#include "tests/infer/tracking_fixture.h"

namespace ddvnb {
namespace {

const testing::TrackingCase& Scene() {
  static const testing::TrackingCase scene(120);
  return scene;
}

void BM_Registration(benchmark::State& state) {
  const testing::TrackingCase& scene = Scene();
  RegistrationOptions options;
  options.compared = state.range(0) ? "log_depth" : "depth";
  options.threads = int(state.range(1));
  state.SetLabel(Cat(options.compared, ", ", options.threads, options.threads > 1 ? " threads" : " thread"));
  Vector6d delta;
  delta << 1.8, -1.92, 1.44, 0.052, 0.042, -0.056;  // 3 mm, 5 deg
  int frame = 0, renders = 0, runs = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d truth = scene.truth[frame].world_from_cam;
    const RegistrationSummary summary =
        Register(scene.depth[frame], scene.camera, truth * PoseFromVector(delta), *scene.renderer, options);
    renders += summary.evaluations;
    ++runs;
    frame = (frame + 7) % int(scene.truth.size());
  }
  state.counters["renders"] = double(renders) / runs;
}
// The same 24 registrations for every variant: their starts and frames, and so their renders, alike.
BENCHMARK(BM_Registration)->ArgsProduct({{0, 1}, {1, 2}})->Iterations(24)->Unit(benchmark::kMillisecond);

// The optimisers compared fairly (the paper registers with Powell; NLopt's PRAXIS is Powell's principal-axis
// method, given its box inside the objective as BOBYQA and Nelder-Mead are given theirs): 24 poses, 8 along
// each of three airways, each started 3 mm / 5 deg off in its own direction, registered on the true depth or on
// the lite depth net's depth of patient-style frames. Counters: the position and rotation errors after (mean and
// median over the 24), the renders, and the share within 1 mm.
struct OptimizerCase {
  std::vector<cv::Mat1f> true_depth, net_depth;  // at the registration's 64 px
  std::vector<Eigen::Isometry3d> truth, start;
  std::vector<const RaycastRenderer*> renderers;
  Camera camera;
};
const OptimizerCase& OptimizerPoses() {
  static const OptimizerCase poses = [] {
    static const testing::TrackingCase scenes[] = {testing::TrackingCase(80, 3), testing::TrackingCase(80, 5),
                                                   testing::TrackingCase(80, 8)};
    ResnetGenerator g_depth = LoadTrainedDepthNet(DDVNB_SOURCE_DIR "/weights/lite", 128, 150);
    OptimizerCase c;
    RegistrationOptions options;
    std::mt19937_64 rng(17);
    for (const testing::TrackingCase& scene : scenes) {
      const Camera net_camera = scene.camera.Resized(128, 128);
      const testing::TexturedSequence frames = testing::RenderTexturedSequence(scene, net_camera);
      for (int k = 0; k < 8; ++k) {
        const int frame = 5 + 10 * k;
        Camera registration_camera;
        c.true_depth.push_back(
            PrepareRegistrationDepth(scene.depth[frame], scene.camera, options, &registration_camera));
        c.net_depth.push_back(PrepareRegistrationDepth(PredictDepth(g_depth, {frames.frames[frame]}, 150, torch::kCPU)
                                                           .front(),
                                                       net_camera, options, nullptr));
        c.camera = registration_camera;
        const auto direction = [&] {
          std::normal_distribution<double> normal;
          return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
        };
        Vector6d delta;
        delta << direction() * 3, direction() * (5 * M_PI / 180);
        c.truth.push_back(scene.truth[frame].world_from_cam);
        c.start.push_back(scene.truth[frame].world_from_cam * PoseFromVector(delta));
        c.renderers.push_back(scene.renderer.get());
      }
    }
    return c;
  }();
  return poses;
}

void BM_RegistrationOptimizer(benchmark::State& state) {
  static const char* kAlgorithms[] = {"praxis", "neldermead", "bobyqa"};
  const OptimizerCase& c = OptimizerPoses();
  RegistrationOptions options;
  options.algorithm = kAlgorithms[state.range(0)];
  const bool net = state.range(1) == 1;
  state.SetLabel(Cat(options.algorithm, net ? ", depth net" : ", true depth"));
  std::vector<double> position_mm, rotation_deg;
  int renders = 0, pose = 0;
  for (auto _ : state) {
    const RegistrationSummary summary =
        Register((net ? c.net_depth : c.true_depth)[pose], c.camera, c.start[pose], *c.renderers[pose], options);
    position_mm.push_back(testing::PositionError(summary.world_from_cam, c.truth[pose]));
    rotation_deg.push_back(RotationAngle(summary.world_from_cam.linear(), c.truth[pose].linear()) * 180 / M_PI);
    renders += summary.evaluations;
    pose = (pose + 1) % int(c.truth.size());
  }
  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["mm_mean"] = mean(position_mm);
  state.counters["mm_median"] = median(position_mm);
  state.counters["deg_mean"] = mean(rotation_deg);
  state.counters["within_1mm"] =
      double(std::count_if(position_mm.begin(), position_mm.end(), [](double e) { return e < 1; })) / position_mm.size();
  state.counters["renders"] = double(renders) / position_mm.size();
}
BENCHMARK(BM_RegistrationOptimizer)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Iterations(24)
    ->Unit(benchmark::kMillisecond);

// The registration's similarity on its own: masked NCC of two depth maps (size x size), the cost of every render.
void BM_MaskedNcc(benchmark::State& state) {
  const testing::TrackingCase& scene = Scene();
  const int size = int(state.range(0));
  cv::Mat1f a, b;
  cv::resize(scene.depth[0], a, {size, size}, 0, 0, cv::INTER_NEAREST);
  cv::resize(scene.depth[5], b, {size, size}, 0, 0, cv::INTER_NEAREST);
  double sum = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sum += MaskedNcc(a, b));
}
BENCHMARK(BM_MaskedNcc)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);

// The back of the trachea from a frame's rings (the automatic start's roll), on a 128 px patient-style frame.
void BM_FindPosteriorWall(benchmark::State& state) {
  const testing::TrackingCase& scene = Scene();
  const Camera camera = scene.camera.Resized(128, 128);
  const Eigen::Isometry3d& pose = scene.truth[0].world_from_cam;
  const cv::Mat3b frame = ShadeFrame(scene.renderer->RenderSurface(camera, pose), camera, pose,
                                     DrawMaterial("patient", 5), RingedSegments(scene.tree), 1);
  for (auto _ : state) benchmark::DoNotOptimize(FindPosteriorWall(frame).contrast);
}
BENCHMARK(BM_FindPosteriorWall)->Unit(benchmark::kMillisecond);

// The local plane the flow's texture subtracts, at the lite nets' 128 px: part of each frame's ego-motion time.
void BM_LocalPlaneFit(benchmark::State& state) {
  cv::Mat1f image(128, 128);
  cv::randu(image, 0, 255);
  const LocalPlaneFit plane(image.size(), 3);
  for (auto _ : state) benchmark::DoNotOptimize(plane.Apply(image).data);
}
BENCHMARK(BM_LocalPlaneFit)->Unit(benchmark::kMillisecond);

// Per frame: the corners followed one frame on, and the PnP solve (a new reference's corners every 10 frames).
void BM_FlowEgoMotion(benchmark::State& state) {
  const testing::TrackingCase& scene = Scene();
  const Camera camera = scene.camera.Resized(128, 128);
  const testing::TexturedSequence sequence = testing::RenderTexturedSequence(scene, camera);
  const std::vector<cv::Mat3b>& frames = sequence.frames;
  const std::vector<cv::Mat1f>& depth = sequence.depth;
  FlowEgoMotion flow(frames, camera, cv::Mat1b(), FlowEgoMotionOptions());
  testing::MemoryDepthSource source(depth, camera);
  int frame = 1;
  for (auto _ : state) {
    const int ref = (frame - 1) / 10 * 10;
    benchmark::DoNotOptimize(flow.RefFromCur(ref, depth[ref], frame, source));
    frame = frame % (int(frames.size()) - 1) + 1;
  }
  state.counters["inliers"] = flow.Stats().mean_inliers;
}
BENCHMARK(BM_FlowEgoMotion)->Unit(benchmark::kMillisecond);

void BM_TrackerRealtime(benchmark::State& state) {
  const testing::TrackingCase& scene = Scene();
  const ConfigReader pose = ConfigReader::FromFile(std::string(DDVNB_SOURCE_DIR) + "/configs/lite/pose.yaml");
  PoseNet net(ReadPoseNetOptions(pose.Section("pose_net")));
  // The lite net runs at 128x128: the true depth is upsampled to it.
  std::vector<cv::Mat1f> depth;
  for (const cv::Mat1f& d : scene.depth) {
    cv::Mat1f up;
    cv::resize(d, up, cv::Size(128, 128), 0, 0, cv::INTER_NEAREST);
    depth.push_back(up);
  }
  PoseNetEgoMotion ego(net, 150, torch::kCPU);
  TrackerOptions options;
  options.schedule = "realtime";
  options.realtime_fps = 0;
  double hz = 0;
  for (auto _ : state) {
    testing::MemoryDepthSource source(depth, scene.camera.Resized(128, 128));
    hz = Track(source, &ego, *scene.renderer, scene.truth[0].world_from_cam, options).Hz();
  }
  state.counters["Hz"] = hz;
}
BENCHMARK(BM_TrackerRealtime)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace ddvnb

int main(int argc, char** argv) {
  at::set_num_threads(1);  // registration's worker takes the other core
  benchmark::Initialize(&argc, argv);
  benchmark::AddCustomContext("cpu_blas", ddvnb::FindCpuBlas().Describe());
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
