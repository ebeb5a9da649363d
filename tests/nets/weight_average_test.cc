#include "nets/weight_average.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

// A net with parameters and a buffer (batch norm's running statistics).
struct SmallNetImpl : torch::nn::Module {
  SmallNetImpl() : linear(register_module("linear", torch::nn::Linear(3, 2))),
                   norm(register_module("norm", torch::nn::BatchNorm1d(2))) {}
  torch::nn::Linear linear;
  torch::nn::BatchNorm1d norm;
};
TORCH_MODULE(SmallNet);

void Fill(torch::nn::Module& net, double value) {
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : net.parameters()) p.fill_(value);
  for (torch::Tensor& b : net.buffers()) b.fill_(value);
}

TEST(WeightAverage, MatchesTheClosedFormOfRepeatedUpdates) {
  // From 0 towards a net held at 1: after k updates every averaged weight is 1 - decay^k; buffers follow at once.
  SmallNet average, net;
  Fill(*average, 0);
  Fill(*net, 1);
  const double decay = 0.9;
  for (int k = 1; k <= 5; ++k) {
    UpdateWeightAverage(*average, *net, decay);
    for (const torch::Tensor& p : average->parameters())
      EXPECT_NEAR(p.max().item<double>(), 1 - std::pow(decay, k), 1e-6) << "update " << k;
  }
  for (const torch::Tensor& b : average->buffers()) EXPECT_EQ(b.min().item<double>(), 1);
  // An average of a moving net: after one update from equal weights, the step is (1 - decay) of the net's.
  CopyWeights(*net, *average);
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : net->parameters()) p.add_(10);
  UpdateWeightAverage(*average, *net, decay);
  const auto averaged = average->parameters(), current = net->parameters();
  for (size_t i = 0; i < averaged.size(); ++i)
    EXPECT_NEAR((current[i] - averaged[i]).max().item<double>(), 9, 1e-5);
}

TEST(WeightAverage, CopyMakesTheSameOutputs) {
  torch::manual_seed(4);
  SmallNet a, b;
  {  // whatever the destination held, a NaN included, a copy leaves none of it
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : b->parameters()) p.fill_(std::nan(""));
  }
  CopyWeights(*a, *b);
  a->eval();
  b->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({4, 3});
  EXPECT_TRUE(torch::equal(a->norm(a->linear(x)), b->norm(b->linear(x))));
}

TEST(WeightAverage, BadInputIsAClearError) {
  SmallNet a, b;
  torch::nn::Linear other(3, 4);
  EXPECT_ERROR_MENTIONS(UpdateWeightAverage(*a, *other, 0.5), "weight average", "parameters");
  EXPECT_ERROR_MENTIONS(UpdateWeightAverage(*a, *b, 1.0), "decay", "[0, 1)");
  EXPECT_ERROR_MENTIONS(UpdateWeightAverage(*a, *b, -0.1), "decay");
}

}  // namespace
}  // namespace ddvnb
