#include "nets/correlation.h"

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

// The definition, as nested loops: out[n][k][y][x] = mean_c a[n][c][y][x] * b[n][c][y+dy][x+dx], 0 outside.
torch::Tensor NaiveCorrelation(const torch::Tensor& a, const torch::Tensor& b, int max_displacement, int stride) {
  const int64_t n = a.size(0), c = a.size(1), h = a.size(2), w = a.size(3);
  const int side = 2 * (max_displacement / stride) + 1;
  torch::Tensor out = torch::zeros({n, side * side, h, w}, a.options());
  auto A = a.accessor<double, 4>(), B = b.accessor<double, 4>();
  auto O = out.accessor<double, 4>();
  for (int64_t i = 0; i < n; ++i)
    for (int ky = 0; ky < side; ++ky)
      for (int kx = 0; kx < side; ++kx) {
        const int dy = -max_displacement + ky * stride, dx = -max_displacement + kx * stride;
        for (int64_t y = 0; y < h; ++y)
          for (int64_t x = 0; x < w; ++x) {
            if (y + dy < 0 || y + dy >= h || x + dx < 0 || x + dx >= w) continue;
            double sum = 0;
            for (int64_t ch = 0; ch < c; ++ch) sum += A[i][ch][y][x] * B[i][ch][y + dy][x + dx];
            O[i][ky * side + kx][y][x] = sum / c;
          }
      }
  return out;
}

TEST(Correlation, MatchesTheNaiveLoops) {
  torch::manual_seed(1);
  for (auto [d, s] : {std::pair{2, 1}, std::pair{4, 2}, std::pair{0, 1}}) {
    const torch::Tensor a = torch::randn({2, 5, 7, 9}, torch::kFloat64), b = torch::randn({2, 5, 7, 9}, torch::kFloat64);
    Correlation correlation(CorrelationOptions{d, s});
    const torch::Tensor fast = correlation->forward(a, b);
    ASSERT_EQ(fast.size(1), correlation->options().OutputChannels());
    EXPECT_LT((fast - NaiveCorrelation(a, b, d, s)).abs().max().item<double>(), 1e-12) << d << "/" << s;
  }
}

TEST(Correlation, GradientMatchesFiniteDifferences) {
  torch::manual_seed(2);
  const torch::Tensor a = torch::randn({1, 3, 5, 5}, torch::kFloat64).requires_grad_(true);
  const torch::Tensor b = torch::randn({1, 3, 5, 5}, torch::kFloat64).requires_grad_(true);
  Correlation correlation(CorrelationOptions{2, 1});
  const torch::Tensor weights = torch::randn({1, 25, 5, 5}, torch::kFloat64);
  const auto objective = [&](const torch::Tensor& x, const torch::Tensor& y) {
    return (correlation->forward(x, y) * weights).sum();
  };
  objective(a, b).backward();
  const double h = 1e-6;
  for (const torch::Tensor* input : {&a, &b}) {
    const torch::Tensor analytic = input->grad();
    for (int64_t flat : {0, 7, 31, 74}) {
      torch::NoGradGuard no_grad;
      torch::Tensor plus = input->detach().clone(), minus = input->detach().clone();
      plus.view(-1)[flat] += h;
      minus.view(-1)[flat] -= h;
      const bool is_a = input == &a;
      const double numeric = ((is_a ? objective(plus, b.detach()) : objective(a.detach(), plus)) -
                              (is_a ? objective(minus, b.detach()) : objective(a.detach(), minus)))
                                 .item<double>() /
                             (2 * h);
      EXPECT_NEAR(analytic.view(-1)[flat].item<double>(), numeric, 1e-6);
    }
  }
}

}  // namespace
}  // namespace ddvnb
