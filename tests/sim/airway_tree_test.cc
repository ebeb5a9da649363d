#include "sim/airway_tree.h"

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

// A trachea along z (radius 8) and one bronchus along x from its end (radius 5, generation 3 for the test).
AirwayTree TwoTubes() {
  AirwayTree tree;
  Branch trachea;
  trachea.start_mm = {0, 0, 0};
  trachea.end_mm = {0, 0, 100};
  trachea.radius_mm = 8;
  trachea.children = {1};
  Branch bronchus;
  bronchus.id = 1;
  bronchus.parent = 0;
  bronchus.start_mm = {0, 0, 100};
  bronchus.end_mm = {40, 0, 100};
  bronchus.radius_mm = 5;
  bronchus.generation = 3;
  tree.branches = {trachea, bronchus};
  tree.Check("test");
  return tree;
}

TEST(AirwayTree, KeepInsideMovesAPointOutsideOntoTheShrunkenTube) {
  const AirwayTree tree = TwoTubes();
  // Inside with the margin: unchanged.
  EXPECT_EQ(tree.KeepInside({3, 0, 50}, 2), Eigen::Vector3d(3, 0, 50));
  // 7 mm off the trachea's axis with a 2 mm margin: radially in to 6 mm.
  EXPECT_TRUE(tree.KeepInside({0, 7, 50}, 2).isApprox(Eigen::Vector3d(0, 6, 50), 1e-12));
  // Far outside: onto the nearest tube's shrunken wall, radially.
  EXPECT_TRUE(tree.KeepInside({20, 0, 40}, 2).isApprox(Eigen::Vector3d(6, 0, 40), 1e-12));
  // Beside the bronchus: onto its wall less the margin (5 - 2), radially from its axis.
  EXPECT_TRUE(tree.KeepInside({30, 0, 110}, 2).isApprox(Eigen::Vector3d(30, 0, 103), 1e-12));
  // A margin wider than the bronchus: onto its axis.
  EXPECT_TRUE(tree.KeepInside({30, 0, 110}, 6).isApprox(Eigen::Vector3d(30, 0, 100), 1e-12));
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 7, 50), Eigen::Vector3d(20, 0, 40), Eigen::Vector3d(30, 4, 104)})
    EXPECT_LE(tree.SignedDistance(tree.KeepInside(p, 2)), -2 + 1e-9);
}

TEST(AirwayTree, PosesAreGroupedByTheGenerationOfTheirBranch) {
  const AirwayTree tree = TwoTubes();
  EXPECT_EQ(tree.BranchAt({0, 0, 50}), 0);
  EXPECT_EQ(tree.BranchAt({30, 0, 100}), 1);
  Trajectory poses(2);
  poses[0].world_from_cam.translation() = Eigen::Vector3d(0, 0, 50);
  poses[1].world_from_cam.translation() = Eigen::Vector3d(30, 1, 100);
  EXPECT_EQ(GenerationGroups(tree, poses), (std::vector<int>{0, 2}));
  EXPECT_EQ(GenerationGroupNames()[2], "3-4");
}

}  // namespace
}  // namespace ddvnb
