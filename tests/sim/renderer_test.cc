// Both backends against closed forms (a ray in a cylinder, a tilted plane that pins the pixel-centre
// convention), against each other on a generated airway, and from several threads.
#include <algorithm>
#include <thread>

#include <gtest/gtest.h>

#include "core/frame_preparation.h"
#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "sim/depth_renderer.h"
#include "sim/osmesa_renderer.h"
#include "sim/raycast_renderer.h"
#include "tests/sim/test_meshes.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Camera SmallCamera(int size = 64) {
  Camera camera;
  camera.width = camera.height = size;
  camera.fx = camera.fy = 0.4 * size;
  camera.cx = camera.cy = (size - 1) / 2.0 + 0.25;  // off-centre on purpose
  camera.near_mm = 1;
  camera.far_mm = 300;
  return camera;
}

class RendererTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RendererTest, CylinderClosedForm) {
  // Camera on the axis of a tube of radius R looking along it: depth = R / sqrt(xn^2 + yn^2).
  const double radius = 8, length = 200;
  const TriangleMesh tube = testing::Tube(radius, -5, length, 256, 4);
  const auto renderer = MakeRenderer(GetParam(), tube);
  const Camera camera = SmallCamera();
  const cv::Mat1f depth = renderer->RenderDepth(camera, Eigen::Isometry3d::Identity());
  // A 256-gon lies between R cos(pi/256) and R from the axis.
  const double tessellation = 1 - std::cos(M_PI / 256);
  int checked = 0;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const double xn = (u - camera.cx) / camera.fx, yn = (v - camera.cy) / camera.fy;
      const double expected = radius / std::hypot(xn, yn);
      if (expected > 0.9 * length) continue;  // looks out of the open end
      EXPECT_NEAR(depth(v, u), expected, expected * (tessellation + 1e-5)) << "pixel " << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, camera.width * camera.height / 2);
}

// An equidistant fisheye (no coefficients): a pixel r pixels from the centre sees the ray theta = r / f off the axis,
// so in the tube its depth is R / tan(theta), a closed form that does not go through Camera::Undistort.
Camera EquidistantFisheye(int size = 64) {
  Camera camera = SmallCamera(size);
  camera.fx = camera.fy = 0.6 * size;  // corners 52 deg off the axis
  camera.lens = LensModel::kFisheye;
  return camera;
}

TEST_P(RendererTest, ThroughAFisheyeTheCylinderIsItsClosedForm) {
  const double radius = 8, length = 200;
  const TriangleMesh tube = testing::Tube(radius, -5, length, 256, 4);
  const auto renderer = MakeRenderer(GetParam(), tube);
  const Camera camera = EquidistantFisheye();
  const SurfaceView view = renderer->RenderSurface(camera, Eigen::Isometry3d::Identity());
  const double tessellation = 1 - std::cos(M_PI / 256);
  int checked = 0;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const double theta = std::hypot(u - camera.cx, v - camera.cy) / camera.fx;
      const double expected = radius / std::tan(theta);
      // osmesa takes each pixel from the nearest pixel of a wider pinhole render (of the same focal length): a ray
      // up to sqrt(2) / 2 of its pixels away, which moves R / tan(theta) by that over f tan(theta).
      const double slack = GetParam() == "osmesa" ? 0.75 / (camera.fx * std::tan(theta)) : 1e-5;
      if (expected * (1 + slack) > 0.9 * length) continue;  // looks (or its neighbour looks) out of the open end
      EXPECT_NEAR(view.depth_mm(v, u), expected, expected * (tessellation + slack)) << "pixel " << u << "," << v;
      // The wall's normal points back at the axis (a neighbour's ray, for osmesa, turns it by its angle about it).
      const cv::Vec3f n = view.normal_cam(v, u);
      const double phi = std::atan2(v - camera.cy, u - camera.cx);
      const double turn = 0.02 + (GetParam() == "osmesa" ? 0.75 / (camera.fx * std::tan(theta)) : 0.0);
      EXPECT_NEAR(n[0], -std::cos(phi), turn) << u << "," << v;
      EXPECT_NEAR(n[1], -std::sin(phi), turn) << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, camera.width * camera.height / 2);
}

// What the tracker reads of a fisheye sequence's true depth (undistorted by FramePreparer) is the pinhole render
// of the same pose, but where resampling takes a neighbour across an edge: undistorted to the lens's own focal
// length and to a shorter one (a wide lens to the nets' pinhole). Interpolated on the surface, the median pixel is
// within 1 % (measured 0.05 % raycast, 0.55 % osmesa, whose wide pinhole render is looked up nearest; nearest
// alone, 1.4 %).
TEST_P(RendererTest, AFisheyeRenderUndistortedIsThePinholeRender) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 3;
  const AirwayTree tree = GenerateAirwayTree(generator, 6);
  AirwayMesherOptions mesher;
  mesher.voxel_mm = 1.0;
  const auto renderer = MakeRenderer(GetParam(), MeshAirway(tree, mesher));
  const Branch& trachea = tree.branches[0];
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), trachea.Direction()).toRotationMatrix();
  world_from_cam.translation() = trachea.start_mm + 0.6 * trachea.Length() * trachea.Direction();
  for (const double zoom : {1.0, 0.85}) {
    Camera fisheye = EquidistantFisheye(64);
    fisheye.distortion = {-0.02, 0.003, 0, 0, 0};
    if (zoom != 1.0) fisheye.undistorted_fx = fisheye.undistorted_fy = zoom * fisheye.fx;
    const cv::Mat1f prepared =
        FramePreparer(fisheye, 64).PrepareDepth(renderer->RenderDepth(fisheye, world_from_cam), "fisheye");
    const cv::Mat1f pinhole = renderer->RenderDepth(fisheye.Undistorted(), world_from_cam);
    int compared = 0, close = 0;
    std::vector<double> relative;
    for (int v = 0; v < 64; ++v)
      for (int u = 0; u < 64; ++u) {
        if (!(prepared(v, u) > 0) || !(pinhole(v, u) > 0)) continue;
        ++compared;
        relative.push_back(std::abs(prepared(v, u) - pinhole(v, u)) / pinhole(v, u));
        if (relative.back() < 0.05) ++close;
      }
    EXPECT_GT(compared, 64 * 64 * 9 / 10) << "zoom " << zoom;
    EXPECT_GT(close, compared * 95 / 100) << close << " of " << compared << ", zoom " << zoom;
    std::nth_element(relative.begin(), relative.begin() + relative.size() / 2, relative.end());
    EXPECT_LT(relative[relative.size() / 2], 0.01) << "zoom " << zoom;
  }
}

TEST_P(RendererTest, TiltedPlanePinsPixelCentres) {
  // The plane z = a + b x (camera frame) has depth a / (1 - b xn) at pixel (u, v), xn = (u - cx) / fx; half a
  // pixel of offset would move it by ~a b / (2 fx) = 0.2 mm here.
  const double a = 30, b = 0.5;
  TriangleMesh plane;
  for (double x : {-200.0, 200.0})
    for (double y : {-200.0, 200.0}) plane.vertices.emplace_back(float(x), float(y), float(a + b * x));
  plane.faces = {{0, 1, 3}, {0, 3, 2}};
  const auto renderer = MakeRenderer(GetParam(), plane);
  const Camera camera = SmallCamera();
  const cv::Mat1f depth = renderer->RenderDepth(camera, Eigen::Isometry3d::Identity());
  for (int v = 0; v < camera.height; v += 3)
    for (int u = 0; u < camera.width; u += 3) {
      const double xn = (u - camera.cx) / camera.fx;
      EXPECT_NEAR(depth(v, u), a / (1 - b * xn), 2e-3) << "pixel " << u << "," << v;
    }
}

TEST_P(RendererTest, PoseMovesTheCamera) {
  // The same tube seen from 2 mm off-axis, turned about x: still within the closed form of a ray from that
  // point, checked through the pose by rendering the tube translated the other way.
  const TriangleMesh tube = testing::Tube(8, -5, 200, 128, 4);
  TriangleMesh shifted = tube;
  for (Eigen::Vector3f& vertex : shifted.vertices) vertex += Eigen::Vector3f(-2, 1, 0);
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.translation() = Eigen::Vector3d(2, -1, 0);
  const Camera camera = SmallCamera(32);
  const cv::Mat1f moved = MakeRenderer(GetParam(), tube)->RenderDepth(camera, world_from_cam);
  const cv::Mat1f reference = MakeRenderer(GetParam(), shifted)->RenderDepth(camera, Eigen::Isometry3d::Identity());
  EXPECT_LT(cv::norm(moved, reference, cv::NORM_INF), 1e-3);
}

TEST_P(RendererTest, NormalsFaceTheCameraAndAreUnit) {
  const TriangleMesh tube = testing::Tube(8, -5, 200, 64, 4);
  const SurfaceView view = MakeRenderer(GetParam(), tube)->RenderSurface(SmallCamera(32), Eigen::Isometry3d::Identity());
  const Camera camera = SmallCamera(32);
  for (int v = 0; v < 32; ++v)
    for (int u = 0; u < 32; ++u) {
      if (view.depth_mm(v, u) <= 0) continue;
      const cv::Vec3f n = view.normal_cam(v, u);
      EXPECT_NEAR(cv::norm(n), 1.0, 1e-3);
      const Eigen::Vector3d ray = camera.Ray({double(u), double(v)});
      EXPECT_LT(n[0] * ray.x() + n[1] * ray.y() + n[2] * ray.z(), 0);
      // On a tube around z the normal is radial: no z component.
      EXPECT_NEAR(n[2], 0.0, 1e-3);
    }
}

// Mean and worst angle (deg) between the rendered normals and a tube's radial normal (towards the axis z).
std::pair<double, double> RadialNormalError(const DepthRenderer& renderer, const Camera& camera,
                                            const Eigen::Isometry3d& pose) {
  const SurfaceView view = renderer.RenderSurface(camera, pose);
  double sum_deg = 0, worst_deg = 0;
  int n = 0;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const float z = view.depth_mm(v, u);
      if (z <= 0 || z > 150) continue;
      const Eigen::Vector3d point = camera.BackProject({double(u), double(v)}, z);
      const Eigen::Vector3d radial = -Eigen::Vector3d(point.x(), point.y(), 0).normalized();
      const cv::Vec3f& normal = view.normal_cam(v, u);
      const double deg =
          std::acos(std::clamp(radial.dot(Eigen::Vector3d(normal[0], normal[1], normal[2])), -1.0, 1.0)) * 180 / M_PI;
      sum_deg += deg;
      worst_deg = std::max(worst_deg, deg);
      ++n;
    }
  EXPECT_GT(n, camera.width * camera.height / 2);
  return {sum_deg / std::max(n, 1), worst_deg};
}

TEST_P(RendererTest, NormalsAreSmoothOnAFacetedTube) {
  // A 12-gon tube seen from its axis: the flat faces are up to 15 deg off the cylinder's radial normal; the vertex
  // normals interpolated across them are within the interpolation's error of it.
  const TriangleMesh tube = testing::Tube(8, -5, 200, 12, 16);
  const Camera camera = SmallCamera();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 20);
  // Smooth (the default).
  const auto [smooth_mean_deg, smooth_worst_deg] = RadialNormalError(*MakeRenderer(GetParam(), tube), camera, pose);
  EXPECT_LT(smooth_mean_deg, 1.0);
  EXPECT_LT(smooth_worst_deg, 3.0);
  // Flat: each face's own, up to 15 deg off.
  RendererOptions flat;
  flat.smooth_normals = false;
  const auto [flat_mean_deg, flat_worst_deg] = RadialNormalError(*MakeRenderer(GetParam(), tube, flat), camera, pose);
  EXPECT_NEAR(flat_mean_deg, 7.5, 1.0);
  EXPECT_NEAR(flat_worst_deg, 15, 0.5);
}

TEST_P(RendererTest, NanPoseIsAnError) {
  const auto renderer = MakeRenderer(GetParam(), testing::Tetrahedron());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation().x() = std::nan("");
  EXPECT_ERROR_MENTIONS(renderer->RenderDepth(SmallCamera(8), pose), "pose");
}

INSTANTIATE_TEST_SUITE_P(Backends, RendererTest, ::testing::Values("raycast", "osmesa"));

Eigen::Isometry3d InsideTrachea(const AirwayTree& tree, double fraction) {
  const Branch& trachea = tree.branches[0];
  Eigen::Matrix3d rotation;
  rotation.col(2) = trachea.Direction();
  rotation.col(1) = (Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(rotation.col(2)) * rotation.col(2)).normalized();
  rotation.col(0) = rotation.col(1).cross(rotation.col(2));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = trachea.start_mm + fraction * (trachea.end_mm - trachea.start_mm) + Eigen::Vector3d(1.5, -1, 0);
  return pose;
}

TEST(Renderers, BackendsAgreeOnAGeneratedAirway) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 4;
  AirwayMesherOptions mesher;
  mesher.voxel_mm = 1.0;
  const AirwayTree tree = GenerateAirwayTree(generator, 21);
  const TriangleMesh mesh = MeshAirway(tree, mesher);
  const RaycastRenderer raycast(mesh);
  const OsmesaRenderer osmesa(mesh);
  for (double fraction : {0.3, 0.85}) {
    const Eigen::Isometry3d pose = InsideTrachea(tree, fraction);
    const cv::Mat1f a = raycast.RenderDepth(SmallCamera(), pose), b = osmesa.RenderDepth(SmallCamera(), pose);
    std::vector<float> differences;
    int disagree = 0;
    for (int v = 0; v < a.rows; ++v)
      for (int u = 0; u < a.cols; ++u) {
        if (a(v, u) > 0 && b(v, u) > 0) differences.push_back(std::abs(a(v, u) - b(v, u)));
        else if ((a(v, u) > 0) != (b(v, u) > 0)) ++disagree;
      }
    ASSERT_GT(differences.size(), a.total() * 9 / 10);
    std::nth_element(differences.begin(), differences.begin() + differences.size() / 2, differences.end());
    EXPECT_LE(differences[differences.size() / 2], 0.05);
    EXPECT_LE(disagree, int(a.total() / 100));
  }
}

// A three-generation airway, coarsely meshed: quick to make, enough to render the trachea of.
AirwayTree SmallAirway() {
  AirwayGeneratorOptions generator;
  generator.max_generation = 3;
  return GenerateAirwayTree(generator, 5);
}
TriangleMesh CoarseMesh(const AirwayTree& tree) {
  AirwayMesherOptions mesher;
  mesher.voxel_mm = 1.5;
  return MeshAirway(tree, mesher);
}

TEST(Renderers, RaycastIsThreadSafe) {
  const AirwayTree tree = SmallAirway();
  const RaycastRenderer renderer(CoarseMesh(tree));
  std::vector<cv::Mat1f> serial, parallel(8);
  for (int i = 0; i < 8; ++i) serial.push_back(renderer.RenderDepth(SmallCamera(), InsideTrachea(tree, 0.1 * i + 0.1)));
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (int i = t; i < 8; i += 2) parallel[i] = renderer.RenderDepth(SmallCamera(), InsideTrachea(tree, 0.1 * i + 0.1));
    });
  for (std::thread& thread : threads) thread.join();
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cv::norm(serial[i], parallel[i], cv::NORM_INF), 0.0);
}

// Rendered into a kept buffer, its rows shared out over a team, a map is the one RenderDepth makes, bit for bit;
// a buffer of the size is written in place, one of another size replaced.
TEST_P(RendererTest, RenderingIntoABufferOverATeamIsRenderDepth) {
  const AirwayTree tree = SmallAirway();
  const auto renderer = MakeRenderer(GetParam(), CoarseMesh(tree));
  ParallelTeam team(2);
  cv::Mat1f buffer(7, 5, 3.0f);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Isometry3d pose = InsideTrachea(tree, 0.15 * i + 0.1);
    const cv::Mat1f expected = renderer->RenderDepth(SmallCamera(), pose);
    const float* before = buffer.empty() || buffer.size() != expected.size() ? nullptr : buffer[0];
    renderer->RenderDepthInto(SmallCamera(), pose, &buffer, i % 2 ? &team : nullptr);
    ASSERT_EQ(buffer.size(), expected.size());
    EXPECT_EQ(cv::norm(buffer, expected, cv::NORM_INF), 0.0) << "pose " << i;
    if (before && GetParam() == std::string("raycast")) {
      EXPECT_EQ(buffer[0], before) << "buffer reallocated";
    }
  }
}

TEST_P(RendererTest, ABadMeshIsAnErrorBeforeItsNormalsAreMade) {
  TriangleMesh mesh = testing::Tetrahedron();
  mesh.faces[2][1] = 99;
  RendererOptions options;
  options.smooth_normals = true;
  EXPECT_ERROR_MENTIONS(MakeRenderer(GetParam(), mesh, options), "face 2", "vertex 99");
}

TEST(Renderers, UnknownBackend) {
  EXPECT_ERROR_MENTIONS(MakeRenderer("vulkan", testing::Tetrahedron()), "vulkan");
}

}  // namespace
}  // namespace ddvnb
