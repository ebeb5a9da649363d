#include "sim/camera_path.h"

#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "core/se3.h"
#include "sim/airway_generator.h"
#include "tests/sim/test_airways.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

AirwayTree Tree(uint64_t seed) {
  AirwayGeneratorOptions options;
  options.max_generation = 6;
  return GenerateAirwayTree(options, seed);
}

// The lung a route is in: the trachea's child it passes through.
int LungOf(const std::vector<int>& route) { return route.size() > 1 ? route[1] : -1; }

TEST(CameraPath, AWholeProcedureGoesDeepInBothLungsAndComesBackOut) {
  for (uint64_t seed : {1, 2, 3}) {
    const AirwayTree tree = Tree(seed);
    const PathOptions options;  // frames 0: the whole procedure
    PathSummary summary;
    const Trajectory path = PlanPath(tree, options, seed, &summary);
    SCOPED_TRACE(summary.BriefReport());
    ASSERT_EQ(int(path.size()), summary.frames);
    EXPECT_TRUE(summary.whole_procedure);
    for (const StampedPose& pose : path)
      ASSERT_LT(tree.SignedDistance(pose.world_from_cam.translation()), -options.wall_margin_mm + 1e-9);
    EXPECT_GE(summary.min_wall_clearance_mm, options.wall_margin_mm);
    ASSERT_EQ(summary.routes.size(), 2u);
    EXPECT_EQ(summary.targets_reached, 2);
    EXPECT_NE(LungOf(summary.routes[0]), LungOf(summary.routes[1]));
    // Generation 5 where the scope reaches one in that lung, else the deepest it reaches.
    std::map<int, int> deepest;  // by lung
    for (const Branch& b : tree.branches) {
      const std::vector<int> route = tree.RouteTo(b.id);
      const bool reachable = std::all_of(route.begin(), route.end(), [&](int id) {
        return tree.branches[id].radius_mm >= options.wall_margin_mm + options.scope_clearance_mm;
      });
      if (reachable) deepest[LungOf(route)] = std::max(deepest[LungOf(route)], b.generation);
    }
    for (const std::vector<int>& route : summary.routes)
      EXPECT_GE(tree.branches[route.back()].generation, std::min(5, deepest[LungOf(route)]));
    // As far out as in, and back where it started.
    EXPECT_NEAR(summary.withdrawn_mm * 2, summary.travelled_mm, 0.15 * summary.travelled_mm);
    EXPECT_LT((path.back().world_from_cam.translation() - path.front().world_from_cam.translation()).norm(), 1e-6);
    // The scope reaches each target's branch: some frame lies within it.
    for (const std::vector<int>& route : summary.routes) {
      const Branch& target = tree.branches[route.back()];
      double nearest = 1e9;
      for (const StampedPose& pose : path)
        nearest = std::min(nearest, DistanceToSegment(pose.world_from_cam.translation(), target.start_mm, target.end_mm));
      EXPECT_LT(nearest, target.radius_mm);
    }
  }
}

TEST(CameraPath, WhereTheTreeStopsAtGenerationFourTheTargetsAreThere) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 4;
  const AirwayTree tree = GenerateAirwayTree(generator, 8);
  PathSummary summary;
  PlanPath(tree, PathOptions(), 1, &summary);
  EXPECT_EQ(summary.deepest_generation, 4) << summary.BriefReport();
}

TEST(CameraPath, InCurvedTaperedBronchiAWholeProcedureKeepsItsMargin) {
  AirwayGeneratorOptions generator;
  generator.curvature = 0.1;
  generator.taper = 0.3;
  for (uint64_t seed : {1, 4}) {
    const AirwayTree tree = GenerateAirwayTree(generator, seed);
    const PathOptions options;
    PathSummary summary;
    const Trajectory path = PlanPath(tree, options, seed, &summary);
    SCOPED_TRACE(summary.BriefReport());
    EXPECT_EQ(summary.targets_reached, 2);
    EXPECT_GE(summary.deepest_generation, 4);
    for (const StampedPose& pose : path)
      ASSERT_LT(tree.SignedDistance(pose.world_from_cam.translation()), -options.wall_margin_mm + 1e-9);
  }
}

TEST(CameraPath, SpeedTimestampsAndSmoothnessOverTheWholeProcedure) {
  const AirwayTree tree = Tree(4);
  PathOptions options;
  options.fps = 25;
  const Trajectory path = PlanPath(tree, options, 9);
  for (size_t i = 1; i < path.size(); ++i) {
    EXPECT_DOUBLE_EQ(path[i].timestamp_s, i / 25.0);
    const double step = (path[i].world_from_cam.translation() - path[i - 1].world_from_cam.translation()).norm();
    // The centreline moves at most speed_max; the off-axis wander adds a little. Where the scope turns from one
    // lung's route into the other's there is no jump.
    ASSERT_LT(step * options.fps, 1.5 * options.speed_max_mm_s) << "frame " << i;
    const double turn = RotationAngle(path[i].world_from_cam.linear(), path[i - 1].world_from_cam.linear());
    // Entering an upper lobe turns the view by ~90 deg within half a second; a flip would be ~180 deg at once.
    ASSERT_LT(turn * 180 / M_PI, 10.0) << "frame " << i;
    EXPECT_TRUE(IsValidPose(path[i].world_from_cam));
  }
}

TEST(CameraPath, WithdrawnLookingAhead) {
  // A bronchoscope is pulled back, not turned round: while it moves out it still looks into the periphery.
  const Trajectory path = PlanPath(Tree(5), PathOptions(), 3);
  int backward = 0, looking_ahead = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d step = path[i].world_from_cam.translation() - path[i - 1].world_from_cam.translation();
    if (step.norm() * 30 < 2) continue;  // slow: pauses and turns
    const double along = step.normalized().dot(path[i].world_from_cam.linear().col(2));
    if (along < 0) ++backward;
    if (along < -0.7) ++looking_ahead;
  }
  EXPECT_GT(backward, int(path.size()) / 4);
  EXPECT_GT(looking_ahead, 0.9 * backward);
}

TEST(CameraPath, FramesTruncateTheProcedure) {
  const AirwayTree tree = Tree(5);
  PathOptions options;
  PathSummary whole;
  const Trajectory full = PlanPath(tree, options, 2, &whole);
  options.frames = 500;
  PathSummary cut;
  const Trajectory opening = PlanPath(tree, options, 2, &cut);
  ASSERT_EQ(opening.size(), 500u);
  EXPECT_FALSE(cut.whole_procedure);
  for (size_t i = 0; i < opening.size(); ++i) ASSERT_TRUE(opening[i].world_from_cam.isApprox(full[i].world_from_cam, 0));
  options.frames = int(full.size()) + 100;  // a procedure shorter than asked simply ends
  EXPECT_EQ(PlanPath(tree, options, 2).size(), full.size());
}

TEST(CameraPath, AGivenTargetIsTheFirst) {
  const AirwayTree tree = Tree(5);
  PathOptions options;
  options.target_branch = tree.Leaves().front();
  PathSummary summary;
  PlanPath(tree, options, 2, &summary);
  EXPECT_EQ(summary.targets_reached, 2) << summary.BriefReport();
  // The route leads to the target, or to its last ancestor wide enough for the scope.
  const std::vector<int> full = tree.RouteTo(options.target_branch);
  const std::vector<int>& route = summary.routes.front();
  ASSERT_LE(route.size(), full.size());
  EXPECT_TRUE(std::equal(route.begin(), route.end(), full.begin()));
  if (route.size() < full.size()) {
    EXPECT_LT(tree.branches[full[route.size()]].radius_mm, options.wall_margin_mm + options.scope_clearance_mm);
  }
}

TEST(CameraPath, DeterministicAndSideRespected) {
  const AirwayTree tree = Tree(6);
  PathOptions options;
  options.frames = 50;
  const Trajectory a = PlanPath(tree, options, 3), b = PlanPath(tree, options, 3), c = PlanPath(tree, options, 4);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].world_from_cam.isApprox(b[i].world_from_cam, 0));
  EXPECT_FALSE(a.back().world_from_cam.isApprox(c.back().world_from_cam, 1e-6));
  // In the trachea the optical axis points down the trachea within the jitter and the look-ahead's turn.
  EXPECT_GT(a[0].world_from_cam.linear().col(2).dot(tree.branches[0].Direction()), std::cos(15 * M_PI / 180));
  options.frames = 0;
  for (const char* side : {"left", "right"}) {
    options.side = side;
    PathSummary summary;
    PlanPath(tree, options, 7, &summary);
    ASSERT_EQ(summary.routes.size(), 2u);
    const std::string& first = tree.branches[summary.routes[0].back()].lobe;
    const std::string& second = tree.branches[summary.routes[1].back()].lobe;
    EXPECT_EQ(first[0] == 'L', std::string(side) == "left") << first;
    EXPECT_NE(second[0] == 'L', std::string(side) == "left") << second;  // then the other lung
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
  options = PathOptions();
  options.frames = -1;
  EXPECT_ERROR_MENTIONS(PlanPath(Tree(1), options, 1), "frames", "-1");
  options = PathOptions();
  options.targets = 0;
  EXPECT_ERROR_MENTIONS(PlanPath(Tree(1), options, 1), "targets", "0");
  options = PathOptions();
  options.speed_min_mm_s = options.speed_max_mm_s = 0;  // a scope that never moves never ends its procedure
  EXPECT_ERROR_MENTIONS(PlanPath(Tree(1), options, 1), "speed_mm_s");
}

TEST(CameraPath, StartsLieAlongTheUpperTracheaAsDrawnEachAProceduresFirstPose) {
  const AirwayTree tree = Tree(1);
  const Branch& trachea = tree.branches.front();
  PathOptions options;
  options.fps = 20;
  const Trajectory starts = PlanStarts(tree, options, 40, 10, 40, 7);
  ASSERT_EQ(starts.size(), 40u);
  double deepest = 0, shallowest = 1e9;
  for (size_t k = 0; k < starts.size(); ++k) {
    EXPECT_DOUBLE_EQ(starts[k].timestamp_s, k / 20.0);
    const Eigen::Vector3d at = starts[k].world_from_cam.translation();
    const double below_entry_mm = (at - trachea.start_mm).dot(trachea.Direction());
    deepest = std::max(deepest, below_entry_mm), shallowest = std::min(shallowest, below_entry_mm);
    EXPECT_LT(tree.SignedDistance(at), -options.wall_margin_mm + 1e-9);
    // Each is the first pose of the procedure that begins at its depth: looking down the trachea.
    EXPECT_GT(starts[k].world_from_cam.linear().col(2).dot(trachea.Direction()), std::cos(30 * M_PI / 180));
  }
  // Uniform over 10-40 mm: 40 draws span most of it (off the axis by the wander, a millimetre or two along it).
  EXPECT_LT(shallowest, 16);
  EXPECT_GT(deepest, 34);
  EXPECT_GT(shallowest, 10 - 3);
  EXPECT_LT(deepest, 40 + 3);
  // A range of one depth: every start there; a seed gives the same starts again.
  const Trajectory fixed = PlanStarts(tree, options, 3, 15, 15, 7);
  for (const StampedPose& start : fixed)
    EXPECT_NEAR((start.world_from_cam.translation() - trachea.start_mm).dot(trachea.Direction()), 15, 3);
  EXPECT_EQ(PlanStarts(tree, options, 3, 15, 15, 7).back().world_from_cam.matrix(), fixed.back().world_from_cam.matrix());
  EXPECT_ERROR_MENTIONS(PlanStarts(tree, options, 3, 20, 10, 7), "starts", "from 20 to 10");
  EXPECT_ERROR_MENTIONS(PlanStarts(tree, options, 3, 10, trachea.Length(), 7), "10 mm short of this airway's carina");
  EXPECT_ERROR_MENTIONS(PlanStarts(tree, options, 0, 10, 20, 7), "0 starts");
}

// The scope begins held from the patient's head, the back at the bottom of the image (the camera's y axis), in a CT
// frame of either handedness of the axes' signs: LPS as the generator makes it, or RAS.
TEST(CameraPath, AProcedureBeginsWithTheBackAtTheBottomOfTheImageInLpsAndRas) {
  for (const AirwayTree& tree : {Tree(1), testing::TurnedToRas(Tree(1))}) {
    const Eigen::Vector3d back = PosteriorAxis(tree);
    PathOptions options;
    options.frames = 1;
    const Eigen::Matrix3d first = PlanPath(tree, options, 4).front().world_from_cam.linear();
    EXPECT_GT(first.col(1).dot(back), std::cos(30 * M_PI / 180)) << "back " << back.transpose();
  }
}

// A trachea given as a polyline (as an imported CT's is) is entered as a straight one: the procedure begins
// start_depth_mm down it, looking and moving down it, not back towards the entry.
TEST(CameraPath, DownATracheaGivenAsAPolylineTheProcedureBeginsLookingDownIt) {
  AirwayTree tree = Tree(1);
  Branch& trachea = tree.branches.front();
  for (double s = 0; s < trachea.Length(); s += 1)
    trachea.polyline.push_back({trachea.start_mm + s * trachea.Direction(), trachea.radius_mm});
  trachea.polyline.push_back({trachea.end_mm, trachea.radius_mm});
  PathOptions options;
  options.frames = 60;
  const Trajectory path = PlanPath(tree, options, 4);
  double below_entry_mm = 0;
  for (const StampedPose& pose : path) {
    EXPECT_GT(pose.world_from_cam.linear().col(2).dot(trachea.Direction()), std::cos(30 * M_PI / 180));
    const double now_mm = (pose.world_from_cam.translation() - trachea.start_mm).dot(trachea.Direction());
    EXPECT_GE(now_mm, below_entry_mm - 0.05);  // never back up the trachea (the wander moves it a little)
    below_entry_mm = std::max(below_entry_mm, now_mm);
  }
  EXPECT_NEAR((path.front().world_from_cam.translation() - trachea.start_mm).dot(trachea.Direction()),
              options.start_depth_mm, 3);
}

}  // namespace
}  // namespace ddvnb
