#include "sim/camera_path.h"

#include <gtest/gtest.h>

#include "core/se3.h"
#include "sim/airway_generator.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

AirwayTree Tree(uint64_t seed) {
  AirwayGeneratorOptions options;
  options.max_generation = 6;
  return GenerateAirwayTree(options, seed);
}

TEST(CameraPath, StaysInsideTheLumenWithTheMargin) {
  for (uint64_t seed : {1, 2, 3}) {
    const AirwayTree tree = Tree(seed);
    PathOptions options;
    options.frames = 900;  // 30 s: deep into the tree
    PathSummary summary;
    const Trajectory path = PlanPath(tree, options, seed, &summary);
    ASSERT_EQ(path.size(), 900u);
    for (const StampedPose& pose : path)
      ASSERT_LT(tree.SignedDistance(pose.world_from_cam.translation()), -options.wall_margin_mm + 1e-9)
          << summary.BriefReport();
    EXPECT_GE(summary.min_wall_clearance_mm, options.wall_margin_mm);
    EXPECT_GT(summary.travelled_mm, 50);
  }
}

TEST(CameraPath, SpeedTimestampsAndSmoothness) {
  const AirwayTree tree = Tree(4);
  PathOptions options;
  options.frames = 600;
  options.fps = 25;
  const Trajectory path = PlanPath(tree, options, 9);
  for (size_t i = 1; i < path.size(); ++i) {
    EXPECT_DOUBLE_EQ(path[i].timestamp_s, i / 25.0);
    const double step = (path[i].world_from_cam.translation() - path[i - 1].world_from_cam.translation()).norm();
    // The centreline moves at most speed_max; the off-axis wander adds a little.
    EXPECT_LT(step * options.fps, 1.5 * options.speed_max_mm_s);
    const double turn = RotationAngle(path[i].world_from_cam.linear(), path[i - 1].world_from_cam.linear());
    // Entering an upper lobe turns the view by ~90 deg within half a second; a flip would be ~180 deg at once.
    EXPECT_LT(turn * 180 / M_PI, 10.0) << "frame " << i;
    EXPECT_TRUE(IsValidPose(path[i].world_from_cam));
  }
}

TEST(CameraPath, LooksAlongThePathAndReachesTheTarget) {
  const AirwayTree tree = Tree(5);
  PathOptions options;
  options.frames = 3000;
  options.target_branch = tree.Leaves().front();
  PathSummary summary;
  const Trajectory path = PlanPath(tree, options, 2, &summary);
  EXPECT_TRUE(summary.reached_target) << summary.BriefReport();
  // The route leads to the target, or to its last ancestor wide enough for the scope.
  const std::vector<int> full = tree.RouteTo(options.target_branch);
  ASSERT_LE(summary.route.size(), full.size());
  EXPECT_TRUE(std::equal(summary.route.begin(), summary.route.end(), full.begin()));
  if (summary.route.size() < full.size())
    EXPECT_LT(tree.branches[full[summary.route.size()]].radius_mm, options.wall_margin_mm + options.scope_clearance_mm);
  // In the trachea the optical axis points down the trachea within the jitter and the look-ahead's turn.
  const Eigen::Vector3d down = tree.branches[0].Direction();
  EXPECT_GT(path[0].world_from_cam.linear().col(2).dot(down), std::cos(15 * M_PI / 180));
}

TEST(CameraPath, DeterministicAndSideRespected) {
  const AirwayTree tree = Tree(6);
  PathOptions options;
  options.frames = 50;
  const Trajectory a = PlanPath(tree, options, 3), b = PlanPath(tree, options, 3), c = PlanPath(tree, options, 4);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].world_from_cam.isApprox(b[i].world_from_cam, 0));
  EXPECT_FALSE(a.back().world_from_cam.isApprox(c.back().world_from_cam, 1e-6));
  for (const char* side : {"left", "right"}) {
    options.side = side;
    PathSummary summary;
    PlanPath(tree, options, 7, &summary);
    const std::string& lobe = tree.branches[summary.route.back()].lobe;
    EXPECT_EQ(lobe[0] == 'L', std::string(side) == "left") << lobe;
  }
}

TEST(CameraPath, BadOptions) {
  PathOptions options;
  options.fps = 0;
  EXPECT_ERROR_MENTIONS(PlanPath(Tree(1), options, 1), "fps");
  options = PathOptions();
  options.target_branch = 100000;
  EXPECT_ERROR_MENTIONS(PlanPath(Tree(1), options, 1), "100000");
  options.target_branch = -2;  // only -1 means "random"
  EXPECT_ERROR_MENTIONS(PlanPath(Tree(1), options, 1), "target_branch", "-2");
}

}  // namespace
}  // namespace ddvnb
