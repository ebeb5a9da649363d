// Localisation benchmarks, lite profile: masked NCC, one registration (64x64, true depth, 3 mm / 5 deg from the
// truth; comparing depth, the paper's, or log depth, the flow config's), one flow ego-motion estimate (128x128
// patient-style frames, true depth, loops of 10 frames), and the tracker's output rate in the realtime schedule
// (er, m = 10, frames as fast as they can be processed) with true depth and the ego-motion net's lite architecture
// (untrained weights: the cost, not the accuracy).
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

#include "core/config.h"
#include "core/depth_metrics.h"
#include "core/se3.h"
#include "infer/flow_ego_motion.h"
#include "infer/sources.h"
#include "nets/net_config.h"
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
  state.SetLabel(options.compared);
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
BENCHMARK(BM_Registration)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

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
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
