#include "nets/checkpoint.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "nets/pose_net.h"
#include "nets/resnet_generator.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(Checkpoint, SaveLoadGivesIdenticalOutputs) {
  testing::TempDir dir;
  torch::manual_seed(3);
  const ResnetGeneratorOptions options{3, 1, 8, 2};
  ResnetGenerator a(options), b(options);
  SaveNet(*a, options.Describe(), dir.Path("g.pt"));
  LoadNet(*b, options.Describe(), dir.Path("g.pt"));
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({1, 3, 32, 32});
  EXPECT_TRUE(torch::equal(a->forward(x), b->forward(x)));
  EXPECT_EQ(CheckpointArchitecture(dir.Path("g.pt")), options.Describe());
}

TEST(Checkpoint, TheSameNetIsTheSameBytesUnderAnyName) {
  // Kept tracks and choices are tied to the nets' checksums (scripts/tracking.sh), so a net saved again must
  // not look like another.
  testing::TempDir dir;
  const ResnetGeneratorOptions options{3, 1, 8, 2};
  ResnetGenerator net(options);
  SaveNet(*net, options.Describe(), dir.Path("g.pt"));
  SaveNet(*net, options.Describe(), dir.Path("g_depth_009.pt"));
  EXPECT_EQ(ReadFile(dir.Path("g.pt")), ReadFile(dir.Path("g_depth_009.pt")));
  ResnetGenerator loaded(options);
  LoadNet(*loaded, options.Describe(), dir.Path("g_depth_009.pt"));
  for (const auto& item : net->named_parameters())
    EXPECT_TRUE(torch::equal(item.value(), loaded->named_parameters()[item.key()])) << item.key();
}

TEST(Checkpoint, AnotherArchitectureIsAClearError) {
  testing::TempDir dir;
  PoseNetOptions lite;
  lite.width = 0.25;
  lite.correlation = {4, 1};
  PoseNet net(lite);
  SaveNet(*net, lite.Describe(), dir.Path("pose.pt"));
  PoseNetOptions other = lite;
  other.width = 0.5;
  PoseNet wider(other);
  EXPECT_ERROR_MENTIONS(LoadNet(*wider, other.Describe(), dir.Path("pose.pt")), "pose.pt", lite.Describe(),
                        other.Describe());
  ResnetGenerator generator(ResnetGeneratorOptions{3, 1, 8, 2});
  EXPECT_ERROR_MENTIONS(LoadNet(*generator, "ResnetGenerator(in=3,out=1,ngf=8,blocks=2)", dir.Path("pose.pt")),
                        "pose.pt", "PoseNet");
}

// LibTorch reads its zip archives without their CRCs: a weight changed inside an intact zip loaded and ran.
TEST(Checkpoint, AWeightChangedOnDiskIsRefusedByItsChecksum) {
  testing::TempDir dir;
  const ResnetGeneratorOptions options{3, 1, 8, 2};
  ResnetGenerator net(options);
  SaveNet(*net, options.Describe(), dir.Path("g.pt"));
  std::string bytes = ReadFile(dir.Path("g.pt"));
  // The first parameter's first four floats, as the archive stores them, point at its record.
  const torch::Tensor first = net->parameters().front().contiguous();
  const std::string weights(static_cast<const char*>(first.data_ptr()), 16);
  const size_t at = bytes.find(weights);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 5] = static_cast<char>(bytes[at + 5] ^ 0x10);  // one float's mantissa bit
  WriteFileAtomically(dir.Path("flipped.pt"), bytes);
  ResnetGenerator loaded(options);
  EXPECT_ERROR_MENTIONS(LoadNet(*loaded, options.Describe(), dir.Path("flipped.pt")), "flipped.pt",
                        "damaged checkpoint", "fails its checksum");
  // Cut short, it is refused too, and the intact file still loads.
  WriteFileAtomically(dir.Path("short.pt"), ReadFile(dir.Path("g.pt")).substr(0, at + 8));
  EXPECT_ERROR_MENTIONS(LoadNet(*loaded, options.Describe(), dir.Path("short.pt")), "short.pt", "checkpoint");
  EXPECT_NO_THROW(LoadNet(*loaded, options.Describe(), dir.Path("g.pt")));
}

// A resume moves the optimiser's state with the nets to the run's device: every Adam tensor goes (the meta device
// stands in for a GPU on a machine without one).
TEST(Checkpoint, AdamStateMovesToTheRunsDeviceWhole) {
  torch::nn::Linear net(3, 2);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3).amsgrad(true));
  net->forward(torch::ones({4, 3})).sum().backward();
  adam.step();
  ASSERT_EQ(adam.state().size(), 2u);
  MoveAdamState(adam, torch::kMeta);
  for (auto& entry : adam.state()) {
    const auto& state = static_cast<const torch::optim::AdamParamState&>(*entry.second);
    for (const torch::Tensor& t : {state.exp_avg(), state.exp_avg_sq(), state.max_exp_avg_sq()})
      EXPECT_TRUE(t.device().is_meta());
  }
}

TEST(Checkpoint, GarbageAndMissingFiles) {
  testing::TempDir dir;
  std::ofstream(dir.Path("junk.pt")) << "not a checkpoint";
  ResnetGenerator net(ResnetGeneratorOptions{3, 1, 8, 2});
  EXPECT_ERROR_MENTIONS(LoadNet(*net, "x", dir.Path("junk.pt")), "junk.pt", "checkpoint");
  EXPECT_ERROR_MENTIONS(LoadNet(*net, "x", dir.Path("absent.pt")), "absent.pt", "no such checkpoint file");
  EXPECT_ERROR_MENTIONS(LoadNet(*net, "x", dir.Path()), "no such checkpoint file");  // a folder
}

}  // namespace
}  // namespace ddvnb
