#include "sim/airway_navigation.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

// The trachea down -z (100 mm) to the carina at the origin; bronchus 1 to +x (40 mm) and 2 to -x (30 mm); 1 splits
// into 3 (20 mm, on along +x) and 4 (25 mm, down -z).
AirwayTree Tree() {
  AirwayTree tree;
  const auto add = [&](int parent, Eigen::Vector3d start, Eigen::Vector3d end, double radius) {
    Branch b;
    b.id = static_cast<int>(tree.branches.size());
    b.parent = parent;
    b.start_mm = start;
    b.end_mm = end;
    b.radius_mm = radius;
    b.generation = parent < 0 ? 0 : tree.branches[parent].generation + 1;
    if (parent >= 0) tree.branches[parent].children.push_back(b.id);
    tree.branches.push_back(b);
  };
  add(-1, {0, 0, 100}, {0, 0, 0}, 8);
  add(0, {0, 0, 0}, {40, 0, 0}, 5);
  add(0, {0, 0, 0}, {-30, 0, 0}, 5);
  add(1, {40, 0, 0}, {60, 0, 0}, 3);
  add(1, {40, 0, 0}, {40, 0, -25}, 3);
  tree.Check("test");
  return tree;
}

TEST(AirwayNavigation, WhereTheScopeIsAlongTheCentreline) {
  const AirwayTree tree = Tree();
  const AirwayLocation in_trachea = Locate(tree, {1, 2, 70});
  EXPECT_EQ(in_trachea.branch, 0);
  EXPECT_NEAR(in_trachea.arc_mm, 30, 1e-9);
  EXPECT_NEAR(FromCarinaMm(tree, in_trachea), -70, 1e-9);
  const AirwayLocation in_four = Locate(tree, {40.5, 1, -10});
  EXPECT_EQ(in_four.branch, 4);
  EXPECT_NEAR(in_four.arc_mm, 10, 1e-9);
  EXPECT_NEAR(FromCarinaMm(tree, in_four), 50, 1e-9);
}

TEST(AirwayNavigation, TheRouteDownUpAndAcross) {
  const AirwayTree tree = Tree();
  const AirwayLocation target = EndOf(tree, 4);  // (40, 0, -25)
  // From the trachea, 30 mm below its start: 70 to the carina, 40 along 1, 25 down 4; first into 1.
  Guidance g = GuideTo(tree, {0, 30}, target);
  EXPECT_NEAR(g.to_target_mm, 135, 1e-9);
  EXPECT_EQ(g.next_branch, 1);
  // From 1, 15 mm in: on to its end (25), then 4; next 4.
  g = GuideTo(tree, {1, 15}, target);
  EXPECT_NEAR(g.to_target_mm, 50, 1e-9);
  EXPECT_EQ(g.next_branch, 4);
  // From 3, 12 mm in (a wrong turn): back 12 to its start (1's end), then down 4; withdraw into 1 first.
  g = GuideTo(tree, {3, 12}, target);
  EXPECT_NEAR(g.to_target_mm, 37, 1e-9);
  EXPECT_EQ(g.next_branch, 1);
  // From the other main bronchus, 10 mm in: back to the carina, along 1, down 4.
  g = GuideTo(tree, {2, 10}, target);
  EXPECT_NEAR(g.to_target_mm, 75, 1e-9);
  EXPECT_EQ(g.next_branch, 0);
  // In the target's branch: the rest of it, no next branch.
  g = GuideTo(tree, {4, 5}, target);
  EXPECT_NEAR(g.to_target_mm, 20, 1e-9);
  EXPECT_EQ(g.next_branch, -1);
  // A target up in the trachea, from 3: back out through 1 and up the trachea.
  g = GuideTo(tree, {3, 12}, {0, 40});
  EXPECT_NEAR(g.to_target_mm, 12 + 40 + 60, 1e-9);
  EXPECT_EQ(g.next_branch, 1);
  EXPECT_ERROR_MENTIONS(EndOf(tree, 9), "no branch 9");
}

TEST(AirwayNavigation, ACurvedBranchIsMeasuredAlongItsPolyline) {
  AirwayTree tree = Tree();
  // Bronchus 2 as a half circle of radius 10 from the carina down to z = -10 and up to (-20, 0, 0).
  Branch& b = tree.branches[2];
  b.end_mm = {-20, 0, 0};
  b.children.clear();
  for (int k = 0; k <= 90; ++k) {
    const double a = M_PI * k / 90;
    b.polyline.push_back({Eigen::Vector3d(-10 + 10 * std::cos(a), 0, -10 * std::sin(a)), 2.0});
  }
  // Its axis is 10 pi long; its lowest point, half way, lies inside (on the axis), the chord's middle outside.
  EXPECT_NEAR(b.AxisLength(), 10 * M_PI, 0.01);
  EXPECT_NEAR(tree.SignedDistance({-10, 0, -10}), -2, 1e-3);
  EXPECT_GT(tree.SignedDistance({-10, 0, -3}), 0);
  const AirwayLocation bottom = Locate(tree, {-10, 0.5, -10.5});
  EXPECT_EQ(bottom.branch, 2);
  EXPECT_NEAR(bottom.arc_mm, 5 * M_PI, 0.02);
  EXPECT_NEAR(GuideTo(tree, bottom, EndOf(tree, 4)).to_target_mm, 5 * M_PI + 65, 0.02);
  // Kept inside, a point beyond the wall lands on the tube of the polyline's radius, not the chord's.
  const Eigen::Vector3d kept = tree.KeepInside({-10, 0, -15}, 0.5);
  EXPECT_NEAR((kept - Eigen::Vector3d(-10, 0, -10)).norm(), 1.5, 1e-3);
}

}  // namespace
}  // namespace ddvnb
