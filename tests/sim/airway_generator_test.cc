#include "sim/airway_generator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(AirwayGenerator, TracheaAndMainBronchiFollowTheAnatomy) {
  const AirwayGeneratorOptions options;
  for (uint64_t seed : {1, 2, 3}) {
    const AirwayTree tree = GenerateAirwayTree(options, seed);
    const Branch& trachea = tree.branches[0];
    EXPECT_GE(trachea.Length(), 100);
    EXPECT_LE(trachea.Length(), 120);
    EXPECT_GE(2 * trachea.radius_mm, 15);
    EXPECT_LE(2 * trachea.radius_mm, 20);
    ASSERT_EQ(trachea.children.size(), 2u);
    const Branch& right = tree.branches[trachea.children[0]];
    const Branch& left = tree.branches[trachea.children[1]];
    const double right_angle = std::acos(right.Direction().dot(trachea.Direction())) * 180 / M_PI;
    const double left_angle = std::acos(left.Direction().dot(trachea.Direction())) * 180 / M_PI;
    EXPECT_NEAR(right_angle, 25, 5.01);
    EXPECT_NEAR(left_angle, 45, 5.01);
    EXPECT_LT(right.Length(), left.Length());          // right main bronchus is short
    EXPECT_GT(right.radius_mm, left.radius_mm);        // and wide
    EXPECT_LT(right.end_mm.x(), 0);                    // patient's right is -x
    EXPECT_GT(left.end_mm.x(), 0);
  }
}

TEST(AirwayGenerator, AtLeastSixGenerationsAndShrinkingBranches) {
  const AirwayTree tree = GenerateAirwayTree(AirwayGeneratorOptions(), 4);
  EXPECT_GE(tree.MaxGeneration(), 6);
  for (const Branch& b : tree.branches)
    for (int c : b.children) {
      EXPECT_LT(tree.branches[c].radius_mm, b.radius_mm);
      EXPECT_EQ(tree.branches[c].generation, b.generation + 1);
      EXPECT_LT((tree.branches[c].start_mm - b.end_mm).norm(), 1e-9);  // daughters leave from the parent's end
    }
}

TEST(AirwayGenerator, KitaokaDiameterRuleBelowTheLobes) {
  // d1 = d0 r^(1/n), d2 = d0 (1-r)^(1/n) imply d1^n + d2^n = d0^n for every dichotomous split.
  const AirwayGeneratorOptions options;
  const AirwayTree tree = GenerateAirwayTree(options, 5);
  int checked = 0;
  for (const Branch& b : tree.branches) {
    if (b.generation < 2 || b.children.size() != 2 || b.lobe == "BI") continue;  // BI splits anatomically
    const double n = options.kitaoka_exponent;
    const double d0 = 2 * b.radius_mm, d1 = 2 * tree.branches[b.children[0]].radius_mm,
                 d2 = 2 * tree.branches[b.children[1]].radius_mm;
    EXPECT_NEAR(std::pow(d1, n) + std::pow(d2, n), std::pow(d0, n), 1e-9 * std::pow(d0, n));
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(AirwayGenerator, DeterministicBySeedAndSeedsDiffer) {
  const AirwayGeneratorOptions options;
  const AirwayTree a = GenerateAirwayTree(options, 11), b = GenerateAirwayTree(options, 11),
                   c = GenerateAirwayTree(options, 12);
  ASSERT_EQ(a.branches.size(), b.branches.size());
  for (size_t i = 0; i < a.branches.size(); ++i) {
    EXPECT_EQ(a.branches[i].end_mm, b.branches[i].end_mm);
    EXPECT_EQ(a.branches[i].radius_mm, b.branches[i].radius_mm);
  }
  EXPECT_NE(a.branches[0].Length(), c.branches[0].Length());
  double carina_shift = (a.branches[0].end_mm - c.branches[0].end_mm).norm();
  EXPECT_GT(carina_shift, 0.1);
}

TEST(AirwayGenerator, CentrelineYamlRoundTrip) {
  testing::TempDir dir;
  const AirwayTree tree = GenerateAirwayTree(AirwayGeneratorOptions(), 6);
  SaveCenterline(tree, dir.Path("centerline.yaml"));
  const AirwayTree back = LoadCenterline(dir.Path("centerline.yaml"));
  ASSERT_EQ(back.branches.size(), tree.branches.size());
  for (size_t i = 0; i < tree.branches.size(); ++i) {
    EXPECT_LT((back.branches[i].end_mm - tree.branches[i].end_mm).norm(), 1e-6);
    EXPECT_NEAR(back.branches[i].radius_mm, tree.branches[i].radius_mm, 1e-6);
    EXPECT_EQ(back.branches[i].children, tree.branches[i].children);
    EXPECT_EQ(back.branches[i].lobe, tree.branches[i].lobe);
  }
}

// Branches grown into space other branches fill are tried again or cut: no two branches that do not meet by design
// (a parent and its child, two siblings) overlap, measured on points every 0.5 mm along their axes (a second route
// to the generator's segment distance, and one that sees the curved axes).
TEST(AirwayGenerator, NoTwoBranchesThatDoNotMeetOverlap) {
  const auto samples = [](const Branch& b) {
    std::vector<Eigen::Vector3d> points;
    const int n = std::max(2, int(b.AxisLength() / 0.5));
    for (int i = 0; i <= n; ++i) points.push_back(b.AxisPoint(b.AxisLength() * i / n));
    return points;
  };
  for (const double curvature : {0.0, 0.08}) {
    for (const uint64_t seed : {3, 4, 7100}) {
      AirwayGeneratorOptions options;
      options.curvature = curvature;
      options.taper = curvature > 0 ? 0.3 : 0;
      const AirwayTree tree = GenerateAirwayTree(options, seed);
      std::vector<std::vector<Eigen::Vector3d>> axes;
      for (const Branch& b : tree.branches) axes.push_back(samples(b));
      double worst_gap = 1e9;
      for (size_t i = 0; i < tree.branches.size(); ++i)
        for (size_t j = i + 1; j < tree.branches.size(); ++j) {
          const Branch &a = tree.branches[i], &b = tree.branches[j];
          if (a.parent == int(j) || b.parent == int(i) || a.parent == b.parent) continue;
          double nearest = 1e9;
          for (const Eigen::Vector3d& p : axes[i])
            for (const Eigen::Vector3d& q : axes[j]) nearest = std::min(nearest, (p - q).norm());
          worst_gap = std::min(worst_gap, nearest - a.radius_mm - b.radius_mm);
          EXPECT_GT(nearest, a.radius_mm + b.radius_mm)
              << "seed " << seed << " curvature " << curvature << ": branches " << i << " and " << j << " overlap";
        }
      EXPECT_LT(worst_gap, 5) << "seed " << seed << ": the tree is not space-filling";
    }
  }
}

TEST(AirwayGenerator, BadOptions) {
  AirwayGeneratorOptions options;
  options.max_generation = 0;
  EXPECT_ERROR_MENTIONS(GenerateAirwayTree(options, 1), "max_generation");
  options = AirwayGeneratorOptions();
  options.flow_ratio_max = 0.7;
  EXPECT_ERROR_MENTIONS(options.Check("sim.yaml"), "sim.yaml", "flow_ratio");
}

TEST(AirwayGenerator, CurvatureAndTaperBowAndNarrowTheBronchiBetweenTheSameEnds) {
  AirwayGeneratorOptions options;
  options.max_generation = 5;
  const AirwayTree straight = GenerateAirwayTree(options, 8);
  for (const Branch& b : straight.branches) EXPECT_TRUE(b.polyline.empty());
  options.curvature = 0.08;
  options.taper = 0.3;
  const AirwayTree curved = GenerateAirwayTree(options, 8);
  ASSERT_EQ(curved.branches.size(), straight.branches.size());
  EXPECT_TRUE(curved.branches[0].polyline.empty()) << "the trachea stays straight";
  for (size_t i = 1; i < curved.branches.size(); ++i) {
    const Branch &b = curved.branches[i], &s = straight.branches[i];
    EXPECT_TRUE(b.start_mm.isApprox(s.start_mm) && b.end_mm.isApprox(s.end_mm)) << "branch " << i;
    ASSERT_GE(b.polyline.size(), 3u);
    EXPECT_TRUE(b.polyline.front().position_mm.isApprox(b.start_mm, 1e-9));
    EXPECT_TRUE(b.polyline.back().position_mm.isApprox(b.end_mm, 1e-9));
    EXPECT_NEAR(b.polyline.front().radius_mm, 1.15 * b.radius_mm, 1e-9);
    EXPECT_NEAR(b.polyline.back().radius_mm, 0.85 * b.radius_mm, 1e-9);
    double bow = 0;
    for (const CenterlinePoint& p : b.polyline) bow = std::max(bow, DistanceToSegment(p.position_mm, b.start_mm, b.end_mm));
    EXPECT_GE(bow, 0.3 * 0.08 * b.Length() - 0.01) << "branch " << i;
    EXPECT_LE(bow, 0.08 * b.Length() + 1e-9) << "branch " << i;
    for (size_t k = 1; k < b.polyline.size(); ++k)
      EXPECT_LE((b.polyline[k].position_mm - b.polyline[k - 1].position_mm).norm(), 1.0 + 1e-9);
  }
}

}  // namespace
}  // namespace ddvnb
