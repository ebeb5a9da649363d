#include "core/parallel.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

// Every item of every loop runs exactly once, whatever the loop's size against the team's, loops back to back
// and loops after the helpers have gone to sleep.
TEST(ParallelTeam, RunsEveryItemOnceLoopAfterLoop) {
  for (int threads : {1, 2, 3}) {
    ParallelTeam team(threads);
    EXPECT_EQ(team.threads(), threads);
    for (int loop = 0; loop < 300; ++loop) {
      const int n = loop % 17;
      std::vector<std::atomic<int>> runs(n);
      for (auto& r : runs) r = 0;
      team.For(n, [&](int i) { ++runs[i]; });
      for (int i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << threads << " threads, loop " << loop << ", item " << i;
      if (loop % 100 == 99) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // past the helpers' spin
    }
  }
}

TEST(ParallelTeam, UsesItsHelpers) {
  ParallelTeam team(2);
  std::atomic<int> inside{0}, most{0};
  team.For(8, [&](int) {
    const int now = ++inside;
    for (int seen = most; now > seen && !most.compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    --inside;
  });
  EXPECT_EQ(most.load(), 2);
}

TEST(ParallelTeam, RethrowsAnItemsErrorAndCarriesOn) {
  ParallelTeam team(2);
  EXPECT_THROW(team.For(20, [](int i) {
    if (i == 7) throw std::runtime_error("item 7");
  }),
               std::runtime_error);
  std::atomic<int> sum{0};
  team.For(10, [&](int i) { sum += i; });
  EXPECT_EQ(sum.load(), 45);
}

TEST(ParallelFor, RunsEveryItemOnceAndRethrows) {
  std::vector<std::atomic<int>> runs(50);
  for (auto& r : runs) r = 0;
  ParallelFor(50, 3, [&](int i) { ++runs[i]; });
  for (int i = 0; i < 50; ++i) EXPECT_EQ(runs[i].load(), 1);
  EXPECT_THROW(ParallelFor(5, 2, [](int) { throw std::runtime_error("x"); }), std::runtime_error);
}

}  // namespace
}  // namespace ddvnb
