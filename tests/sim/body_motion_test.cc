// CT-to-body mismatch: the static deformation's RMS and wavelength, breathing's amplitudes and period, the scope
// carried by the tissue, a refitted BVH against a fresh build, and a tube under a uniform translation against the
// same tube seen from the camera translated the other way.
#include <gtest/gtest.h>

#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "sim/body_motion.h"
#include "sim/raycast_renderer.h"
#include "sim/sequence_scene.h"
#include "tests/sim/test_meshes.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

RendererOptions Deformable() {
  RendererOptions options;
  options.deformable = true;
  return options;
}

Camera SmallCamera() {
  Camera camera;
  camera.width = camera.height = 48;
  camera.fx = camera.fy = 20;
  camera.cx = camera.cy = 23.5;
  camera.near_mm = 1;
  camera.far_mm = 300;
  return camera;
}

struct Airway {
  AirwayTree tree;
  TriangleMesh mesh;
};

const Airway& SmallAirway() {
  static const Airway airway = [] {
    AirwayGeneratorOptions generator;
    generator.max_generation = 4;
    AirwayMesherOptions mesher;
    mesher.voxel_mm = 1.5;
    Airway a;
    a.tree = GenerateAirwayTree(generator, 12);
    a.mesh = MeshAirway(a.tree, mesher);
    return a;
  }();
  return airway;
}

Eigen::Isometry3d InTrachea(const AirwayTree& tree, double fraction) {
  const Branch& trachea = tree.branches[0];
  Eigen::Matrix3d rotation;
  rotation.col(2) = trachea.Direction();
  rotation.col(0) = rotation.col(2).unitOrthogonal();
  rotation.col(1) = rotation.col(2).cross(rotation.col(0));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = trachea.start_mm + fraction * (trachea.end_mm - trachea.start_mm);
  return pose;
}

double MeanSquaredChange(const BodyMotion& body, const TriangleMesh& mesh, double step_mm) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < mesh.vertices.size(); i += 7) {
    const Eigen::Vector3d x = mesh.vertices[i].cast<double>();
    // A direction of its own per vertex, so that no wave is seen only along its crest.
    const Eigen::Vector3d direction = Eigen::Vector3d(std::sin(i * 1.3), std::cos(i * 2.1), std::sin(i * 0.7)).normalized();
    sum += (body.StaticAt(x + step_mm * direction) - body.StaticAt(x)).squaredNorm();
    ++n;
  }
  return sum / n;
}

TEST(BodyMotion, TheStaticDeformationHasTheRmsAndTheWavelengthAsked) {
  const Airway& airway = SmallAirway();
  BodyMotionOptions options;
  options.static_rms_mm = 2;
  options.static_wavelength_mm = 60;
  options.seed = 3;
  const BodyMotion body(airway.mesh, airway.tree, options);
  double sum_squares = 0;
  for (const Eigen::Vector3f& vertex : airway.mesh.vertices)
    sum_squares += body.Displacement(vertex.cast<double>(), 0).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum_squares / airway.mesh.vertices.size()), 2.0, 1e-9);
  // Smooth at a millimetre, decorrelated at half a wavelength: a plane wave of wave number k changes by
  // 2 rms^2 (1 - sinc(k d)) on average over directions.
  EXPECT_LT(MeanSquaredChange(body, airway.mesh, 1.0), 0.02 * 4);
  EXPECT_GT(MeanSquaredChange(body, airway.mesh, 30.0), 1.2 * 4);
  // The same seed gives the same field; another seed another.
  const BodyMotion again(airway.mesh, airway.tree, options);
  options.seed = 4;
  const BodyMotion other(airway.mesh, airway.tree, options);
  const Eigen::Vector3d x = airway.mesh.vertices[100].cast<double>();
  EXPECT_EQ(body.StaticAt(x), again.StaticAt(x));
  EXPECT_GT((body.StaticAt(x) - other.StaticAt(x)).norm(), 1e-3);
}

TEST(BodyMotion, BreathingHasTheAmplitudesAsConfiguredAtTheTracheaAndTheLowestPointAndItsPeriod) {
  const Airway& airway = SmallAirway();
  BodyMotionOptions options;
  options.breathing_mm = 8;
  options.breathing_trachea_mm = 1;
  options.breathing_period_s = 4;
  const BodyMotion body(airway.mesh, airway.tree, options);
  const Branch& trachea = airway.tree.branches[0];
  const Eigen::Vector3d caudal = trachea.Direction();
  const Eigen::Vector3d mid_trachea = 0.5 * (trachea.start_mm + trachea.end_mm);
  EXPECT_NEAR(body.BreathingAt(mid_trachea).dot(caudal), 1.0, 1e-9);
  Eigen::Vector3d lowest = trachea.end_mm;
  for (const Branch& branch : airway.tree.branches)
    for (const CenterlinePoint& point : branch.AxisPoints())
      if ((point.position_mm - lowest).dot(caudal) > 0) lowest = point.position_mm;
  EXPECT_NEAR(body.BreathingAt(lowest).dot(caudal), 8.0, 1e-9);
  // Mostly cranio-caudal: the lateral expansion is at most breathing_lateral of the local amplitude.
  for (size_t i = 0; i < airway.mesh.vertices.size(); i += 11) {
    const Eigen::Vector3d b = body.BreathingAt(airway.mesh.vertices[i].cast<double>());
    const double along = b.dot(caudal);
    EXPECT_LE((b - along * caudal).norm(), 0.3 * along + 1e-9);
  }
  // Exhaled at t = 0 and every period, fully inhaled half a period later.
  EXPECT_EQ(body.Displacement(lowest, 0).norm(), 0.0);
  EXPECT_NEAR((body.Displacement(lowest, 2.0) - body.BreathingAt(lowest)).norm(), 0, 1e-12);
  EXPECT_NEAR((body.Displacement(lowest, 5.0) - body.Displacement(lowest, 1.0)).norm(), 0, 1e-9);
  EXPECT_NEAR(body.BreathingPhase(1.0), 0.5, 1e-12);
}

TEST(BodyMotion, TheLocalRotationOfARigidRotationIsThatRotation) {
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const Eigen::Vector3d centre(10, -4, 7);
  const auto displacement = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return (rotation - Eigen::Matrix3d::Identity()) * (x - centre);
  };
  EXPECT_LT((LocalRotation(displacement, Eigen::Vector3d(3, 1, 2)) - rotation).norm(), 1e-9);
  // A pure stretch turns nothing.
  const auto stretch = [](const Eigen::Vector3d& x) -> Eigen::Vector3d { return Eigen::Vector3d(0.2 * x.x(), 0, 0); };
  EXPECT_LT((LocalRotation(stretch, Eigen::Vector3d(3, 1, 2)) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(BodyMotion, TheScopeIsCarriedByTheTissueAroundIt) {
  const Airway& airway = SmallAirway();
  BodyMotionOptions options;
  options.static_rms_mm = 3;
  options.breathing_mm = 6;
  options.seed = 5;
  const BodyMotion body(airway.mesh, airway.tree, options);
  const Eigen::Isometry3d model_pose = InTrachea(airway.tree, 0.7);
  const Eigen::Isometry3d body_pose = body.BodyPose(model_pose, 1.3);
  EXPECT_LT((body_pose.translation() - model_pose.translation() - body.Displacement(model_pose.translation(), 1.3))
                .norm(),
            1e-12);
  // Its axes are turned by the rotation part of the deformation gradient F: R^T F is the stretch left, symmetric.
  Eigen::Matrix3d gradient = Eigen::Matrix3d::Identity();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d step = 0.1 * Eigen::Vector3d::Unit(axis);
    gradient.col(axis) += (body.Displacement(model_pose.translation() + step, 1.3) -
                           body.Displacement(model_pose.translation() - step, 1.3)) / 0.2;
  }
  ASSERT_GT((gradient - Eigen::Matrix3d::Identity()).norm(), 0.01);  // the tissue does deform here
  const Eigen::Matrix3d turn = body_pose.linear() * model_pose.linear().transpose();
  const Eigen::Matrix3d stretch = turn.transpose() * gradient;
  EXPECT_LT((stretch - stretch.transpose()).norm(), 1e-3);
  EXPECT_GT(stretch.determinant(), 0);
  EXPECT_LT((body_pose.linear() * body_pose.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
}

TEST(BodyMotion, ARefittedRendererRendersAsAFreshBuildOfTheBodysMesh) {
  const Airway& airway = SmallAirway();
  BodyMotionOptions options;
  options.static_rms_mm = 2;
  options.breathing_mm = 8;
  options.seed = 9;
  const BodyMotion body(airway.mesh, airway.tree, options);
  RaycastRenderer deforming(airway.mesh, Deformable());
  std::vector<Eigen::Vector3f> vertices;
  const Camera camera = SmallCamera();
  for (double t : {1.0, 2.0, 0.3, 1.0}) {
    body.BodyVertices(t, &vertices);
    deforming.MoveVertices(vertices);
    const RaycastRenderer fresh(body.BodyMesh(t));
    for (double fraction : {0.2, 0.8}) {
      const Eigen::Isometry3d pose = body.BodyPose(InTrachea(airway.tree, fraction), t);
      const cv::Mat1f refit = deforming.RenderDepth(camera, pose), built = fresh.RenderDepth(camera, pose);
      ASSERT_GT(cv::countNonZero(built), int(built.total() / 2));
      EXPECT_LT(cv::norm(refit, built, cv::NORM_INF), 1e-3) << "t " << t << " fraction " << fraction;
    }
  }
  // And the body is not the model: the refit moved something.
  const RaycastRenderer model(airway.mesh);
  const Eigen::Isometry3d pose = InTrachea(airway.tree, 0.8);
  EXPECT_GT(cv::norm(deforming.RenderDepth(camera, pose), model.RenderDepth(camera, pose), cv::NORM_L1) /
                double(camera.width * camera.height),
            0.1);
}

// A tube along z and a "trachea" along x whose carina is its lowest point: breathing is then one translation
// along x, across the tube.
struct TranslatedTube {
  TriangleMesh tube = testing::Tube(8, -5, 200, 128, 8);
  AirwayTree tree;
  BodyMotionOptions options;
  TranslatedTube() {
    Branch trachea;
    trachea.start_mm = {0, 0, 0};
    trachea.end_mm = {1, 0, 0};
    trachea.radius_mm = 8;
    tree.branches = {trachea};
    options.breathing_mm = options.breathing_trachea_mm = 3;
    options.breathing_lateral = 0;
    options.breathing_period_s = 4;
  }
};

TEST(BodyMotion, ATubeUnderAUniformTranslationRendersAsTheTranslatedTube) {
  const TranslatedTube setup;
  const BodyMotion body(setup.tube, setup.tree, setup.options);
  std::vector<Eigen::Vector3f> vertices;
  body.BodyVertices(2.0, &vertices);  // fully inhaled: 3 mm along x
  for (size_t i = 0; i < vertices.size(); ++i)
    ASSERT_LT((vertices[i] - setup.tube.vertices[i] - Eigen::Vector3f(3, 0, 0)).norm(), 1e-5);
  RaycastRenderer deforming(setup.tube, Deformable());
  deforming.MoveVertices(vertices);
  const RaycastRenderer model(setup.tube);
  const Camera camera = SmallCamera();
  Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity();
  camera_pose.translation() = Eigen::Vector3d(1, -2, 0);
  Eigen::Isometry3d shifted = camera_pose;
  shifted.translation().x() -= 3;
  // A camera that stays where it was sees the tube moved 3 mm: as the model seen from 3 mm the other way.
  EXPECT_LT(cv::norm(deforming.RenderDepth(camera, camera_pose), model.RenderDepth(camera, shifted), cv::NORM_INF),
            1e-3);
  // The scope moves with the tissue: its view is the model's from the model pose, turned by nothing.
  const SequenceScene scene(body, "raycast");
  StampedPose pose;
  pose.timestamp_s = 2.0;
  pose.world_from_cam = camera_pose;
  EXPECT_LT((scene.ScenePose(pose).translation() - Eigen::Vector3d(4, -2, 0)).norm(), 1e-12);
  EXPECT_LT((scene.ScenePose(pose).linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT(cv::norm(scene.Render(camera, pose, false).depth_mm, model.RenderDepth(camera, camera_pose), cv::NORM_INF),
            1e-3);
}

TEST(BodyMotion, BadOptionsAndBadUsesAreErrors) {
  const TranslatedTube setup;
  BodyMotionOptions options;
  options.static_rms_mm = -1;
  EXPECT_ERROR_MENTIONS(options.Check("render"), "render", "static_rms_mm");
  options = BodyMotionOptions();
  options.breathing_period_s = std::nan("");
  EXPECT_ERROR_MENTIONS(options.Check("render"), "breathing_period_s");
  options = BodyMotionOptions();
  options.breathing_lateral = 2;
  EXPECT_ERROR_MENTIONS(options.Check("render"), "breathing_lateral");
  EXPECT_ERROR_MENTIONS(BodyMotion(setup.tube, AirwayTree(), setup.options), "centreline");
  const BodyMotion body(setup.tube, setup.tree, setup.options);
  EXPECT_ERROR_MENTIONS(SequenceScene(body, "osmesa"), "breathing", "raycast", "osmesa");
  EXPECT_ERROR_MENTIONS(MakeRenderer("osmesa", setup.tube, Deformable()), "osmesa", "raycast");
  RaycastRenderer fixed(setup.tube);
  EXPECT_ERROR_MENTIONS(fixed.MoveVertices(setup.tube.vertices), "deformable");
  RaycastRenderer deforming(setup.tube, Deformable());
  EXPECT_ERROR_MENTIONS(deforming.MoveVertices({Eigen::Vector3f::Zero()}), "1 vertices", "mesh of");
  std::vector<Eigen::Vector3f> vertices = setup.tube.vertices;
  vertices[5].x() = std::nanf("");
  EXPECT_ERROR_MENTIONS(deforming.MoveVertices(vertices), "vertex 5", "not finite");
}

}  // namespace
}  // namespace ddvnb
