#include "infer/centreline_search.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/depth_metrics.h"
#include "core/error.h"
#include "core/se3.h"
#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "sim/camera_path.h"
#include "sim/raycast_renderer.h"
#include "tests/sim/test_airways.h"

namespace ddvnb {
namespace {

// A generated airway to generation 4, its mesh and a 64 px camera.
struct SmallAirway {
  static AirwayTree Tree() {
    AirwayGeneratorOptions generator;
    generator.max_generation = 4;
    return GenerateAirwayTree(generator, 12);
  }
  static TriangleMesh Mesh(const AirwayTree& tree) {
    AirwayMesherOptions mesher;
    mesher.voxel_mm = 1.0;
    return MeshAirway(tree, mesher);
  }
  static Camera SmallCamera() {
    Camera camera;
    camera.width = camera.height = 64;
    camera.fx = camera.fy = 26.1;
    camera.cx = camera.cy = 31.5;
    return camera;
  }
  AirwayTree tree = Tree();
  RaycastRenderer renderer{Mesh(tree)};
  Camera camera = SmallCamera();
};

TEST(Initialisation, FindsTheFirstPoseOfASequenceInTheTrachea) {
  const SmallAirway airway;
  const AirwayTree& tree = airway.tree;
  const RaycastRenderer& renderer = airway.renderer;
  const Camera& camera = airway.camera;
  PathOptions path;
  path.frames = 1;
  // 40 mm above the carina: the bifurcation ahead is what fixes a pose in a straight trachea (a cylinder's depth
  // is the same at every point of its axis).
  path.start_depth_mm = tree.branches[0].Length() - 40;
  const Eigen::Isometry3d truth = PlanPath(tree, path, 4).front().world_from_cam;
  const cv::Mat1f depth = renderer.RenderDepth(camera, truth);
  const RegistrationSummary found = InitializeAtTrachea(tree, depth, camera, renderer, RegistrationOptions());
  EXPECT_LT((found.world_from_cam.translation() - truth.translation()).norm(), 1.0) << found.BriefReport();
  EXPECT_GT(found.world_from_cam.linear().col(2).dot(truth.linear().col(2)), std::cos(2 * M_PI / 180));
  EXPECT_GT(found.ncc, 0.95);
}

// From the upper trachea, 8 mm below its entry, with true depth: scored with the absolute term, the search picks
// a candidate 10 mm or more deeper; it finds the first pose with NCC alone (of log depth) and refinements that go
// on past their search box, or told how far below the entry the video begins. A start above the entry is an error.
TEST(Initialisation, FromTheUpperTracheaTheAbsoluteTermMissesWhatNccWithHopsOrTheStartDepthFind) {
  const SmallAirway airway;
  for (uint64_t seed : {2, 5}) {
    PathOptions path;
    path.frames = 1;
    path.start_depth_mm = 8;
    const Eigen::Isometry3d truth = PlanPath(airway.tree, path, seed).front().world_from_cam;
    const cv::Mat1f depth = airway.renderer.RenderDepth(airway.camera, truth);
    RegistrationOptions registration;
    registration.compared = "log_depth";
    CentrelineSearchOptions search;
    const auto expect_found = [&](const RegistrationSummary& found, double within_mm) {
      EXPECT_LT((found.world_from_cam.translation() - truth.translation()).norm(), within_mm) << found.BriefReport();
      EXPECT_GT(found.world_from_cam.linear().col(2).dot(truth.linear().col(2)), std::cos(5 * M_PI / 180));
    };
    const RegistrationSummary absolute =
        InitializeAtTrachea(airway.tree, depth, airway.camera, airway.renderer, registration, search);
    EXPECT_GT((absolute.world_from_cam.translation() - truth.translation()).norm(), 10.0) << absolute.BriefReport();
    expect_found(InitializeAtTrachea(airway.tree, depth, airway.camera, airway.renderer, registration, search,
                                     cv::Mat1b(), path.start_depth_mm),
                 2.0);
    search.absolute = false;
    search.hops = 5;
    expect_found(InitializeAtTrachea(airway.tree, depth, airway.camera, airway.renderer, registration, search), 1.0);
    EXPECT_THROW(InitializeAtTrachea(airway.tree, depth, airway.camera, airway.renderer, registration, search,
                                     cv::Mat1b(), -2.0),
                 Error);
  }
}

// A start's roll follows the depth, unless a start_roll_margin holds it where a scope is held, the back at the bottom
// of the image, found from the anatomy (here in RAS, where the frame's y axis is anterior). A margin of 1 outweighs
// any NCC: the start held so keeps that roll against a depth that shows the scope turned 90 deg from it. Told where
// the frame shows the back (start_roll "rings"), the start is turned to it, where it is and looking as it did.
TEST(Initialisation, AStartRollMarginHoldsTheBackAtTheBottomOfTheImageAndTheRingsTurnIt) {
  const AirwayTree tree = testing::TurnedToRas(SmallAirway::Tree());
  TriangleMesh mesh = SmallAirway::Mesh(SmallAirway::Tree());
  for (Eigen::Vector3f& v : mesh.vertices) v = Eigen::AngleAxisf(float(M_PI), Eigen::Vector3f::UnitZ()) * v;
  const RaycastRenderer renderer(mesh);
  const Camera camera = SmallAirway::SmallCamera();
  const Eigen::Vector3d posterior = *PosteriorDirection(tree);
  const Branch& trachea = tree.branches[0];
  const double below_entry_mm = trachea.Length() - 40;
  const Eigen::Vector3d z = trachea.Direction(), back = (posterior - posterior.dot(z) * z).normalized();
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = trachea.AxisPoint(below_entry_mm);
  const Eigen::Vector3d y = Eigen::AngleAxisd(M_PI / 2, z) * back;  // turned 90 deg from the back
  truth.linear() << y.cross(z), y, z;
  const cv::Mat1f depth = renderer.RenderDepth(camera, truth);
  CentrelineSearchOptions search;
  const auto start = [&](std::optional<Eigen::Vector2d> back_in_image = std::nullopt) {
    return InitializeAtTrachea(tree, depth, camera, renderer, RegistrationOptions(), search, {}, below_entry_mm,
                               back_in_image);
  };
  const double within = std::cos(10 * M_PI / 180);
  const RegistrationSummary free = start();
  EXPECT_GT(free.world_from_cam.linear().col(1).dot(y), within) << free.BriefReport();
  search.start_roll = "bottom";
  search.start_roll_margin = 1;
  const RegistrationSummary held = start();
  EXPECT_GT(held.world_from_cam.linear().col(1).dot(back), within) << held.BriefReport();

  search.start_roll = "rings";
  search.start_roll_margin = 0;
  const RegistrationSummary unseen = start();  // no rings seen: the depth's roll
  EXPECT_TRUE(unseen.world_from_cam.isApprox(free.world_from_cam, 1e-12));
  const RegistrationSummary turned = start(Eigen::Vector2d(1, 0));  // the back at the image's right
  EXPECT_GT(turned.world_from_cam.linear().col(0).dot(back), within) << turned.BriefReport();
  EXPECT_LT((turned.world_from_cam.translation() - free.world_from_cam.translation()).norm(), 1e-9);
  EXPECT_GT(turned.world_from_cam.linear().col(2).dot(free.world_from_cam.linear().col(2)), 1 - 1e-12);

  search.start_roll_margin = -1;
  EXPECT_THROW(start(), Error);
  search.start_roll = "depth";  // a margin for a roll nobody expects
  search.start_roll_margin = 1;
  EXPECT_THROW(start(), Error);
  search.start_roll = "bottom";
  search.start_roll_margin = 0;
  EXPECT_THROW(start(), Error);
  search.start_roll = "up";
  EXPECT_THROW(start(), Error);
}

// The scope mask's hidden corners do not count: what lies there (here, a wall 3 mm off) leaves the pose as it is.
TEST(Initialisation, WhatTheScopeMaskHidesDoesNotCount) {
  const SmallAirway airway;
  PathOptions path;
  path.frames = 1;
  path.start_depth_mm = airway.tree.branches[0].Length() - 40;
  const Eigen::Isometry3d truth = PlanPath(airway.tree, path, 4).front().world_from_cam;
  cv::Mat1f depth = airway.renderer.RenderDepth(airway.camera, truth);
  cv::Mat1b mask(depth.size(), uchar(0));
  cv::circle(mask, {32, 32}, 30, 255, -1);
  depth.setTo(3.0f, mask == 0);
  const RegistrationSummary masked = InitializeAtTrachea(airway.tree, depth, airway.camera, airway.renderer,
                                                         RegistrationOptions(), {}, mask);
  EXPECT_LT((masked.world_from_cam.translation() - truth.translation()).norm(), 1.0) << masked.BriefReport();
  EXPECT_GT(masked.ncc, 0.95);
  const RegistrationSummary unmasked =
      InitializeAtTrachea(airway.tree, depth, airway.camera, airway.renderer, RegistrationOptions());
  EXPECT_LT(unmasked.ncc, masked.ncc - 0.01) << unmasked.BriefReport();  // the same corners counted
}

// A ball around a point clips each axis to a chord: 2 sqrt(r^2 - d^2) long, centred on the point's projection.
TEST(CentrelineSearch, StretchesNearAPointAreTheAxesChordsInItsBall) {
  const AirwayTree tree = testing::TwoTubes();
  const std::vector<AxisStretch> near = StretchesNear(tree, {3, 0, 50}, 5);  // 3 mm off the trachea's axis
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].branch, 0);
  EXPECT_NEAR(near[0].from_mm, 46, 1e-9);
  EXPECT_NEAR(near[0].to_mm, 54, 1e-9);
  const std::vector<AxisStretch> at_carina = StretchesNear(tree, {0, 0, 95}, 10);
  ASSERT_EQ(at_carina.size(), 2u);
  EXPECT_NEAR(at_carina[0].from_mm, 85, 1e-9);
  EXPECT_NEAR(at_carina[0].to_mm, 100, 1e-9);  // clipped at the trachea's end
  EXPECT_NEAR(at_carina[1].from_mm, 0, 1e-9);
  EXPECT_NEAR(at_carina[1].to_mm, std::sqrt(100.0 - 25.0), 1e-9);
  EXPECT_TRUE(StretchesNear(tree, {30, 0, 50}, 5).empty());
}

// A scope lost 20 mm from where it was last seen, in a main bronchus, is found from the centreline around there.
TEST(CentrelineSearch, OnACurvedBranchTheStretchIsAnArcOfItsPolyline) {
  AirwayTree tree = testing::TwoTubes();
  // The bronchus as a half circle of radius 10 from the trachea's end (0, 0, 100) to (20, 0, 100), through (10, 0, 110).
  Branch& bronchus = tree.branches[1];
  bronchus.end_mm = {20, 0, 100};
  for (int k = 0; k <= 90; ++k) {
    const double a = M_PI * k / 90;
    bronchus.polyline.push_back({Eigen::Vector3d(10 - 10 * std::cos(a), 0, 100 + 10 * std::sin(a)), 3.0});
  }
  // The circle's points within 3 mm of its top lie 2 asin(3 / 20) radians of arc either side of it.
  const std::vector<AxisStretch> stretches = StretchesNear(tree, {10, 0, 110}, 3);
  ASSERT_EQ(stretches.size(), 1u);
  EXPECT_EQ(stretches[0].branch, 1);
  const double half = 10 * 2 * std::asin(3.0 / 20);
  EXPECT_NEAR(stretches[0].from_mm, 5 * M_PI - half, 0.02);
  EXPECT_NEAR(stretches[0].to_mm, 5 * M_PI + half, 0.02);
  // Along it the axis is the circle's, not the chord's.
  EXPECT_LT((bronchus.AxisPoint(5 * M_PI) - Eigen::Vector3d(10, 0, 110)).norm(), 0.01);
  EXPECT_LT(std::abs(bronchus.AxisDirection(5 * M_PI).dot(Eigen::Vector3d::UnitZ())), 0.04);
}

TEST(CentrelineSearch, FindsALostScopeAroundItsLastGoodPose) {
  const SmallAirway airway;
  const AirwayTree& tree = airway.tree;
  const RaycastRenderer& renderer = airway.renderer;
  const Camera& camera = airway.camera;
  PathOptions path;
  path.start_depth_mm = tree.branches[0].Length() - 10;
  path.frames = 120;
  path.pause_probability = 0;
  const Trajectory poses = PlanPath(tree, path, 4);
  const Eigen::Isometry3d last_good = poses[0].world_from_cam;
  int lost = 1;  // the first frame 20 mm on
  while ((poses[lost].world_from_cam.translation() - last_good.translation()).norm() < 20) ++lost;
  const Eigen::Isometry3d truth = poses[lost].world_from_cam;
  const auto wall_distance = [&](const Branch& b) {
    return DistanceToSegment(truth.translation(), b.start_mm, b.end_mm) - b.radius_mm;
  };
  const Branch& trachea = tree.branches[0];
  ASSERT_TRUE(std::any_of(trachea.children.begin(), trachea.children.end(),
                          [&](int c) { return wall_distance(tree.branches[c]) < wall_distance(trachea); }))
      << "still in the trachea";
  const RegistrationSummary found =
      SearchCentreline(tree, StretchesNear(tree, last_good.translation(), 30), renderer.RenderDepth(camera, truth),
                       camera, renderer, RegistrationOptions());
  EXPECT_LT((found.world_from_cam.translation() - truth.translation()).norm(), 1.0) << found.BriefReport();
  EXPECT_GT(found.ncc, 0.95);
  // Given a rotation prior a quarter turn off in roll, the bifurcation, which does see roll, still decides.
  Eigen::Isometry3d rolled = last_good;  // where the scope was last seen, 20 mm back
  rolled.linear() = truth.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  const RegistrationSummary against_prior =
      SearchCentreline(tree, StretchesNear(tree, last_good.translation(), 30), renderer.RenderDepth(camera, truth),
                       camera, renderer, RegistrationOptions(), {}, cv::Mat1b(), rolled);
  EXPECT_LT((against_prior.world_from_cam.translation() - truth.translation()).norm(), 1.0)
      << against_prior.BriefReport() << " against " << found.BriefReport();
  EXPECT_LT(RotationAngle(against_prior.world_from_cam.linear(), truth.linear()) * 180 / M_PI, 5.0);
}

// A trachea alone: a straight tube of radius 8 mm from the origin along +z.
AirwayTree StraightTube(double length_mm) {
  AirwayTree tube;
  tube.branches.resize(1);
  tube.branches[0].end_mm = {0, 0, length_mm};
  tube.branches[0].radius_mm = 8;
  tube.Check("tube");
  return tube;
}

// In a round tube with a flat end, depth is the same at every roll: the search keeps the roll it is given. (Without
// the prior, the candidates' rolls start from a fixed direction 100 deg away from the truth's.)
TEST(CentrelineSearch, KeepsThePriorsRollWhereDepthCannotSeeRoll) {
  const AirwayTree tube = StraightTube(120);
  const RaycastRenderer renderer(SmallAirway::Mesh(tube));
  const Camera camera = SmallAirway::SmallCamera();
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();  // looking down +z from 40 mm in, rolled 100 deg
  truth.linear() = Eigen::AngleAxisd(100 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0, 0, 40);
  const cv::Mat1f depth = renderer.RenderDepth(camera, truth);
  const auto roll_error_deg = [&](const RegistrationSummary& found) {
    return SplitViewAndRoll(truth.linear().transpose() * found.world_from_cam.linear()).roll_rad * 180 / M_PI;
  };
  Eigen::Isometry3d prior = truth;
  prior.translation().z() += 3;
  const RegistrationSummary found = SearchCentreline(tube, StretchesNear(tube, truth.translation(), 10), depth,
                                                     camera, renderer, RegistrationOptions(), {}, cv::Mat1b(), prior);
  EXPECT_LT((found.world_from_cam.translation() - truth.translation()).norm(), 1.0) << found.BriefReport();
  EXPECT_LT(roll_error_deg(found), 5.0) << found.BriefReport();
}

// Far down a long tube whose end lies beyond z_max, places along the axis differ in NCC by less than the prior's
// cost of a few cm: the search keeps the one nearest to the prior's position (without the prior it finds z = 120).
TEST(CentrelineSearch, OfPlacesThatLookAlikeKeepsTheOneNearestThePrior) {
  const AirwayTree tube = StraightTube(400);
  const RaycastRenderer renderer(SmallAirway::Mesh(tube));
  const Camera camera = SmallAirway::SmallCamera();
  RegistrationOptions registration;
  registration.z_max_mm = 100;
  CentrelineSearchOptions options;
  options.absolute = false;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0, 0, 120);
  const cv::Mat1f depth = ClampDepth(renderer.RenderDepth(camera, truth), registration.z_max_mm);
  const std::vector<AxisStretch> stretches = {{0, 20, 250}};
  for (const double prior_z : {60.0, 180.0}) {
    Eigen::Isometry3d prior = truth;
    prior.translation().z() = prior_z;
    const RegistrationSummary found =
        SearchCentreline(tube, stretches, depth, camera, renderer, registration, options, cv::Mat1b(), prior);
    EXPECT_NEAR(found.world_from_cam.translation().z(), prior_z, 10.0) << found.BriefReport();
  }
}

}  // namespace
}  // namespace ddvnb
