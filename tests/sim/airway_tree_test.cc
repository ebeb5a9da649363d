#include "sim/airway_tree.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "sim/airway_generator.h"
#include "sim/centerline_accuracy.h"
#include "tests/sim/test_airways.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(AirwayTree, KeepInsideMovesAPointOutsideOntoTheShrunkenTube) {
  const AirwayTree tree = testing::TwoTubes();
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
  const AirwayTree tree = testing::TwoTubes();
  EXPECT_EQ(tree.BranchAt({0, 0, 50}), 0);
  EXPECT_EQ(tree.BranchAt({30, 0, 100}), 1);
  Trajectory poses(2);
  poses[0].world_from_cam.translation() = Eigen::Vector3d(0, 0, 50);
  poses[1].world_from_cam.translation() = Eigen::Vector3d(30, 1, 100);
  EXPECT_EQ(GenerationGroups(tree, poses), (std::vector<int>{0, 2}));
  EXPECT_EQ(GenerationGroupNames()[2], "3-4");
}

TEST(AirwayTree, ACurvedBranchsPolylineRoundTripsAndEveryPointIsARowOfTheCsv) {
  AirwayTree tree = testing::TwoTubes();
  // The bronchus as a quarter circle of radius 40 from the trachea's end, narrowing from 5 to 3 mm.
  for (int k = 0; k <= 8; ++k) {
    const double a = M_PI / 2 * k / 8;
    tree.branches[1].polyline.push_back({Eigen::Vector3d(40 * std::sin(a), 0, 100 + 40 * (1 - std::cos(a))), 5 - 0.25 * k});
  }
  const testing::TempDir dir;
  SaveCenterline(tree, dir.Path("centerline.yaml"));
  const AirwayTree back = LoadCenterline(dir.Path("centerline.yaml"));
  ASSERT_EQ(back.branches[1].polyline.size(), 9u);
  EXPECT_TRUE(back.branches[0].polyline.empty());
  for (int k = 0; k <= 8; ++k) {
    EXPECT_TRUE(back.branches[1].polyline[k].position_mm.isApprox(tree.branches[1].polyline[k].position_mm, 1e-9));
    EXPECT_DOUBLE_EQ(back.branches[1].polyline[k].radius_mm, tree.branches[1].polyline[k].radius_mm);
  }
  SaveCenterlineCsv(tree, dir.Path("centerline.csv"));
  std::ifstream csv(dir.Path("centerline.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "branch,parent,generation,lobe,x,y,z,radius");
  int trachea_rows = 0, bronchus_rows = 0;
  while (std::getline(csv, line)) (line.rfind("0,-1,", 0) == 0 ? trachea_rows : bronchus_rows)++;
  EXPECT_EQ(trachea_rows, 101) << "the straight trachea sampled every 1 mm over 100 mm";
  EXPECT_EQ(bronchus_rows, 9);
}

TEST(CenterlineAccuracy, ABronchusMovedOffItsAxisIsCountedOff) {
  const AirwayTree truth = testing::TwoTubes();
  AirwayTree extracted = truth;
  for (Branch& b : extracted.branches)
    for (int k = 0; k <= int(b.Length()); ++k) b.polyline.push_back({b.start_mm + k * b.Direction(), b.radius_mm});
  const CenterlineAccuracy same = CompareCenterlines(truth, extracted);
  EXPECT_DOUBLE_EQ(same.points_near_axis, 1.0);
  EXPECT_EQ(same.points, 101 + 41);
  EXPECT_DOUBLE_EQ(same.worst_coverage, 1.0);
  // The trachea's one child is one tube with it to the truth; the extraction says generation 3.
  EXPECT_EQ(same.true_count, (std::map<int, int>{{0, 1}}));
  EXPECT_EQ(same.extracted_count, (std::map<int, int>{{0, 1}, {3, 1}}));
  EXPECT_EQ(same.lobe_mismatches, 0);
  // The bronchus (radius 5: a point is near within 1.5 mm) 3 mm off in y: none of its points is near a true axis
  // (the trachea's end, radius 8, takes 2.4 mm). In a frame 100 mm away, as the truth is moved there.
  Eigen::Isometry3d scanner_from_model = Eigen::Isometry3d::Identity();
  scanner_from_model.translation() = Eigen::Vector3d(0, 0, 100);
  for (Branch& b : extracted.branches) {
    for (CenterlinePoint& p : b.polyline) p.position_mm = scanner_from_model * p.position_mm;
    b.start_mm = scanner_from_model * b.start_mm;
    b.end_mm = scanner_from_model * b.end_mm;
  }
  for (CenterlinePoint& p : extracted.branches[1].polyline) p.position_mm.y() += 3;
  extracted.branches[1].lobe = "RMB";
  const CenterlineAccuracy moved = CompareCenterlines(truth, extracted, scanner_from_model);
  EXPECT_DOUBLE_EQ(moved.points_near_axis, 101.0 / 142) << moved.BriefReport();
  EXPECT_EQ(moved.lobe_mismatches, 1);
}

// Superior x left is the back in any right-handed frame; a CT's frame has it along one of its axes.
TEST(AirwayTree, TheBackIsTheAnatomysInAnyRightHandedFrame) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 4;
  const AirwayTree tree = GenerateAirwayTree(generator, 12);
  const std::optional<Eigen::Vector3d> posterior = PosteriorDirection(tree);
  ASSERT_TRUE(posterior);
  EXPECT_GT(posterior->dot(Eigen::Vector3d::UnitY()), std::cos(20 * M_PI / 180)) << posterior->transpose();  // LPS
  EXPECT_NEAR(posterior->dot(tree.branches[0].Direction()), 0, 1e-9);
  EXPECT_EQ(PosteriorAxis(tree), Eigen::Vector3d::UnitY());
  const AirwayTree ras = testing::TurnedToRas(tree);
  const std::optional<Eigen::Vector3d> turned = PosteriorDirection(ras);
  ASSERT_TRUE(turned);
  EXPECT_LT((*turned - Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()) * *posterior).norm(), 1e-9);
  EXPECT_EQ(PosteriorAxis(ras), -Eigen::Vector3d::UnitY());  // RAS: y is anterior
  AirwayTree unlabelled = tree;
  for (Branch& b : unlabelled.branches) b.lobe = "";
  EXPECT_FALSE(PosteriorDirection(unlabelled));
  EXPECT_EQ(PosteriorAxis(unlabelled), Eigen::Vector3d::UnitY());
}

}  // namespace
}  // namespace ddvnb
