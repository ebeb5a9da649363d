#include "sim/frame_shader.h"

#include <gtest/gtest.h>

#include "sim/airway_generator.h"
#include "tests/sim/test_airways.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Camera Camera32() {
  Camera camera;
  camera.width = camera.height = 32;
  camera.fx = camera.fy = 16;
  camera.cx = camera.cy = 15.5;
  return camera;
}

// A fronto-parallel wall at z mm with normals towards the camera.
SurfaceView Wall(double z) {
  SurfaceView view;
  view.depth_mm = cv::Mat1f(32, 32, float(z));
  view.normal_cam = cv::Mat3f(32, 32, cv::Vec3f(0, 0, -1));
  return view;
}

Material Plain() {
  Material m = DrawMaterial("patient", 1);
  m.mottling = 0;
  m.vessel_density = 0;
  m.ring_contrast = 0;
  m.vignetting = 0;
  m.noise_sigma = 0;
  m.blur_sigma_px = 0;
  m.specular = 0;
  return m;
}

TEST(FrameShader, LightFallsOffWithDistanceAndAngle) {
  // Light at the camera on a flat wall: brightness ~ cos(theta) / d^2 = z^2 ... i.e. greatest at the centre.
  const cv::Mat3b frame = ShadeFrame(Wall(20), Camera32(), Eigen::Isometry3d::Identity(), Plain(), {}, 0);
  const auto brightness = [&](int u, int v) { return frame(v, u)[2] + frame(v, u)[1] + frame(v, u)[0]; };
  EXPECT_GT(brightness(15, 15), brightness(8, 15));
  EXPECT_GT(brightness(8, 15), brightness(0, 15));
  EXPECT_GT(brightness(15, 15), brightness(0, 0));
  // Red mucosa: red channel dominates.
  EXPECT_GT(frame(15, 15)[2], frame(15, 15)[1]);
}

TEST(FrameShader, AmbientLightFallsOffWithDistanceToo) {
  // Walls seen edge-on (normal across the ray) get no direct light, only the ambient: the left half at 10 mm,
  // the right half at 30 mm. The inter-reflected light comes from the scope's own light, so it falls with 1/d^2
  // like the rest: in linear light the far half is 9x darker (a constant floor would make both halves equal).
  const Camera camera = Camera32();
  SurfaceView view;
  view.depth_mm = cv::Mat1f(32, 32);
  view.normal_cam = cv::Mat3f(32, 32);
  for (int v = 0; v < 32; ++v)
    for (int u = 0; u < 32; ++u) {
      view.depth_mm(v, u) = u < 16 ? 10.0f : 30.0f;
      const Eigen::Vector3d across = camera.Ray({double(u), double(v)}).cross(Eigen::Vector3d::UnitY()).normalized();
      view.normal_cam(v, u) = cv::Vec3f(float(across.x()), float(across.y()), float(across.z()));
    }
  Material m = Plain();
  m.ambient = 0.05;
  const cv::Mat3b frame = ShadeFrame(view, camera, Eigen::Isometry3d::Identity(), m, {}, 0);
  // Pixels 8 and 23 sit symmetrically about cx = 15.5: the same ray length, so only z differs.
  const auto linear = [&](int u) { return std::pow(frame(15, u)[2] / 255.0, 2.2); };
  ASSERT_GT(frame(15, 23)[2], 20);  // far enough from black for the quantisation to stay small
  EXPECT_NEAR(linear(8) / linear(23), 9.0, 0.5);
}

TEST(FrameShader, InvalidDepthIsBlackAndNoiseIsSeeded) {
  SurfaceView view = Wall(15);
  view.depth_mm(3, 4) = 0;
  Material m = DrawMaterial("patient", 2);
  const cv::Mat3b a = ShadeFrame(view, Camera32(), Eigen::Isometry3d::Identity(), m, {}, 1);
  const cv::Mat3b b = ShadeFrame(view, Camera32(), Eigen::Isometry3d::Identity(), m, {}, 1);
  const cv::Mat3b c = ShadeFrame(view, Camera32(), Eigen::Isometry3d::Identity(), m, {}, 2);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  m.blur_sigma_px = 0;
  const cv::Mat3b sharp = ShadeFrame(view, Camera32(), Eigen::Isometry3d::Identity(), m, {}, 1);
  EXPECT_LE(sharp(3, 4)[2], 12);  // only sensor noise where nothing was hit
}

TEST(FrameShader, TextureIsFixedOnTheSurface) {
  // Slide the camera along a wall by one pixel's footprint: the albedo (frame / untextured frame, in linear
  // light) moves by exactly one pixel, because the texture belongs to the surface, not to the image.
  Material textured = DrawMaterial("patient", 3);
  textured.noise_sigma = 0;
  textured.blur_sigma_px = 0;
  textured.vignetting = 0;
  textured.specular = 0;
  Material plain = textured;
  plain.mottling = 0;
  plain.vessel_density = 0;
  const double z = 16;  // fx = 16: one pixel is 1 mm on the wall
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation().x() = 1.0;
  const auto albedo = [&](const Eigen::Isometry3d& pose) {
    const cv::Mat3b a = ShadeFrame(Wall(z), Camera32(), pose, textured, {}, 0);
    const cv::Mat3b b = ShadeFrame(Wall(z), Camera32(), pose, plain, {}, 0);
    cv::Mat1f ratio(32, 32);
    for (int v = 0; v < 32; ++v)
      for (int u = 0; u < 32; ++u)
        ratio(v, u) = std::pow(a(v, u)[1] / 255.0f, 2.2f) / std::max(1e-3f, std::pow(b(v, u)[1] / 255.0f, 2.2f));
    return cv::Mat1f(ratio / cv::mean(ratio(cv::Rect(8, 8, 16, 16)))[0]);  // auto-gain is per frame
  };
  const cv::Mat1f a = albedo(Eigen::Isometry3d::Identity()), b = albedo(moved);
  double matched = 0, unmatched = 0;
  for (int v = 8; v < 24; ++v)
    for (int u = 8; u < 24; ++u) {
      matched += std::abs(a(v, u + 1) - b(v, u));
      unmatched += std::abs(a(v, u) - b(v, u));
    }
  EXPECT_LT(matched, 0.3 * unmatched);
}

TEST(FrameShader, StylesDifferAndUnknownStyleFails) {
  const Material patient = DrawMaterial("patient", 4), phantom = DrawMaterial("phantom", 4);
  EXPECT_GT(patient.vessel_density, 0);
  EXPECT_EQ(phantom.vessel_density, 0);
  EXPECT_NE(DrawMaterial("patient", 5).mucosa_rgb, patient.mucosa_rgb);  // per-case variation
  EXPECT_ERROR_MENTIONS(DrawMaterial("cartoon", 1), "cartoon");
}

TEST(FrameShader, ValueNoiseIsSmoothAndBounded) {
  double previous = ValueNoise({0.0, 0.3, 0.7}, 1);
  for (int i = 1; i <= 1000; ++i) {
    const double value = ValueNoise({i * 0.01, 0.3, 0.7}, 1);
    EXPECT_LE(std::abs(value), 1.0);
    EXPECT_LT(std::abs(value - previous), 0.05);
    previous = value;
  }
}

// The rings leave the trachea's and main bronchi's back open, the back as the anatomy has it in the CT's frame.
TEST(FrameShader, TheRingsBackIsTheAnatomysInLpsAndRas) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 3;
  const AirwayTree lps = GenerateAirwayTree(generator, 4);
  for (const AirwayTree& tree : {lps, testing::TurnedToRas(lps)}) {
    const std::vector<RingedSegment> rings = RingedSegments(tree);
    ASSERT_EQ(rings.size(), 3u);  // the trachea and the two main bronchi
    for (const RingedSegment& ring : rings) EXPECT_EQ(ring.posterior, PosteriorAxis(tree));
  }
  EXPECT_EQ(RingedSegments(testing::TurnedToRas(lps)).front().posterior, -Eigen::Vector3d::UnitY());
}

}  // namespace
}  // namespace ddvnb
