// Network benchmarks, 2 threads: forward time of G_depth and of the ego-motion net at the lite (128x128, narrow)
// and paper (256x256, full widths) profiles, and one training step of each (forward, backward, Adam).
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

#include "losses/pose_loss.h"
#include "nets/cpu_blas.h"
#include "nets/net_config.h"
#include "nets/pose_net.h"
#include "nets/resnet_generator.h"

namespace ddvnb {
namespace {

struct Profile {
  int size;
  ResnetGeneratorOptions generator;
  PoseNetOptions pose;
};

// The profiles as configs/{lite,paper}/{depth,pose}.yaml define them.
Profile GetProfile(int which) {
  const std::string dir = std::string(DDVNB_SOURCE_DIR) + "/configs/" + (which == 0 ? "lite" : "paper") + "/";
  const ConfigReader depth = ConfigReader::FromFile(dir + "depth.yaml");
  const ConfigReader pose = ConfigReader::FromFile(dir + "pose.yaml");
  return {depth.Get<int>("image_size"), ReadResnetGeneratorOptions(depth.Section("g_depth"), 3, 1),
          ReadPoseNetOptions(pose.Section("pose_net"))};
}

void BM_GeneratorForward(benchmark::State& state) {
  const Profile profile = GetProfile(int(state.range(0)));
  ResnetGenerator net(profile.generator);
  net->eval();
  torch::NoGradGuard no_grad;
  const int batch = int(state.range(1));
  const torch::Tensor x = torch::rand({batch, 3, profile.size, profile.size}) * 2 - 1;
  for (auto _ : state) benchmark::DoNotOptimize(net->forward(x));
  state.counters["frames"] = benchmark::Counter(batch, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PoseNetForward(benchmark::State& state) {
  const Profile profile = GetProfile(int(state.range(0)));
  PoseNet net(profile.pose);
  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::rand({1, 1, profile.size, profile.size}), b = torch::rand({1, 1, profile.size, profile.size});
  for (auto _ : state) benchmark::DoNotOptimize(net->forward(a, b));
}

void BM_PoseNetTrainStep(benchmark::State& state) {
  const Profile profile = GetProfile(int(state.range(0)));
  PoseNet net(profile.pose);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-5));
  const int batch = 8;
  const torch::Tensor a = torch::rand({batch, 1, profile.size, profile.size});
  const torch::Tensor b = torch::rand({batch, 1, profile.size, profile.size});
  const torch::Tensor truth = torch::randn({batch, 6});
  for (auto _ : state) {
    adam.zero_grad();
    PoseLoss(net->forward(a, b), truth).backward();
    adam.step();
  }
  state.counters["batch"] = batch;
}

void BM_GeneratorTrainStep(benchmark::State& state) {
  const Profile profile = GetProfile(int(state.range(0)));
  ResnetGenerator net(profile.generator);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-4).betas({0.5, 0.999}));
  const torch::Tensor x = torch::rand({1, 3, profile.size, profile.size}) * 2 - 1;
  for (auto _ : state) {
    adam.zero_grad();
    net->forward(x).abs().mean().backward();
    adam.step();
  }
}

// Arg: 0 = lite, 1 = paper.
// Batches of the frames a loop asks for at once (offline, every frame is there): per frame, against one at a time.
BENCHMARK(BM_GeneratorForward)->Args({0, 1})->Args({0, 4})->Args({0, 10})->Args({1, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoseNetForward)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeneratorTrainStep)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoseNetTrainStep)->Arg(0)->Unit(benchmark::kMillisecond);
// Paper-size training steps take seconds to a minute on a CPU (they are meant for a GPU): one iteration each.
BENCHMARK(BM_GeneratorTrainStep)->Arg(1)->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoseNetTrainStep)->Arg(1)->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ddvnb

int main(int argc, char** argv) {
  at::set_num_threads(2);
  benchmark::Initialize(&argc, argv);
  benchmark::AddCustomContext("cpu_blas", ddvnb::FindCpuBlas().Describe());
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
