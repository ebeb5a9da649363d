// Frame artefacts: the image motion of a translation and a rotation against closed forms, motion blur of an edge
// against the box filter it must be, the planned events' rates and lengths, and what each artefact does to a frame.
#include "sim/frame_artefacts.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

Camera Pinhole(int size = 64) {
  Camera camera;
  camera.width = camera.height = size;
  camera.fx = camera.fy = 40;
  camera.cx = camera.cy = (size - 1) / 2.0;
  camera.near_mm = 1;
  camera.far_mm = 300;
  return camera;
}

Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

TEST(ImageMotion, ASidewaysStepPastAPlaneShiftsEveryPixelByFTOverZ) {
  const Camera camera = Pinhole();
  const cv::Mat1f plane(64, 64, 20.0f);  // fronto-parallel at 20 mm
  // The camera moved 2 mm along +x since the frame before: the plane moves -fx * 2 / 20 = -4 px.
  const Eigen::Isometry3d cam_from_previous = Translation(2, 0, 0).inverse();
  const cv::Mat2f motion = ImageMotion(plane, camera, cam_from_previous);
  for (int v = 0; v < 64; v += 7)
    for (int u = 0; u < 64; u += 7) {
      EXPECT_NEAR(motion(v, u)[0], -4.0, 1e-4);
      EXPECT_NEAR(motion(v, u)[1], 0.0, 1e-4);
    }
}

TEST(ImageMotion, ARotationMovesNearAndFarAlike) {
  const Camera camera = Pinhole();
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const cv::Mat2f near = ImageMotion(cv::Mat1f(64, 64, 10.0f), camera, turn);
  const cv::Mat2f far = ImageMotion(cv::Mat1f::zeros(64, 64), camera, turn);  // no surface: at infinity
  EXPECT_LT(cv::norm(near, far, cv::NORM_INF), 1e-3);
  // At the centre, a turn of 0.05 rad about y moves the image by fx tan(0.05).
  EXPECT_NEAR(std::abs(far(32, 32)[0]), 40 * std::tan(0.05), 0.05);
}

TEST(MotionBlur, AnEdgeIsSpreadByTheBoxOfTheExposuresMotion) {
  const Camera camera = Pinhole();
  cv::Mat3b frame(64, 64, cv::Vec3b(0, 0, 0));
  frame(cv::Rect(32, 0, 32, 64)).setTo(cv::Vec3b(200, 200, 200));
  ArtefactOptions options;
  options.motion_blur_exposure = 0.5;
  // Motion -8 px (a 4 mm step at 20 mm): over half the interval the pixel saw what lies 0..4 px behind it now.
  const cv::Mat3b blurred = ApplyArtefacts(frame, cv::Mat1f(64, 64, 20.0f), camera, Translation(4, 0, 0).inverse(),
                                           options, FrameArtefacts(), 0);
  // Five samples at offsets 0, -1, ..., -4 px.
  for (int u = 26; u < 40; ++u) {
    int bright = 0;
    for (int k = 0; k <= 4; ++k) bright += (u - k) >= 32;
    EXPECT_NEAR(blurred(30, u)[0], 200.0 * bright / 5, 1.0) << "u " << u;
  }
  // Without motion, nothing changes.
  const cv::Mat3b still =
      ApplyArtefacts(frame, cv::Mat1f(64, 64, 20.0f), camera, Eigen::Isometry3d::Identity(), options, FrameArtefacts(), 0);
  EXPECT_EQ(cv::norm(still, frame, cv::NORM_INF), 0);
}

double CoveredFraction(const std::vector<FrameArtefacts>& plan, bool (*covered)(const FrameArtefacts&)) {
  int n = 0;
  for (const FrameArtefacts& frame : plan) n += covered(frame);
  return double(n) / double(plan.size());
}

TEST(PlanArtefacts, EventsCoverAboutTheirRateAndLastAsLongAsTheyShould) {
  ArtefactOptions options;
  options.occlusion_rate = 0.05;
  options.exposure_jump_rate = 0.03;
  options.dark_frame_rate = 0.01;
  const std::vector<FrameArtefacts> plan = PlanArtefacts(options, 100000, 3);
  EXPECT_NEAR(CoveredFraction(plan, [](const FrameArtefacts& f) { return !f.occluders.empty(); }), 0.05, 0.008);
  EXPECT_NEAR(CoveredFraction(plan, [](const FrameArtefacts& f) { return f.gain != 1; }), 0.03, 0.005);
  EXPECT_NEAR(CoveredFraction(plan, [](const FrameArtefacts& f) { return f.dark; }), 0.01, 0.002);
  int run = 0, longest_dark = 0;
  for (const FrameArtefacts& frame : plan) {
    run = frame.dark ? run + 1 : 0;
    longest_dark = std::max(longest_dark, run);
    if (frame.gain != 1) {
      EXPECT_TRUE((frame.gain >= 1.25 - 1e-9 && frame.gain <= 1.8 + 1e-9) ||
                  (frame.gain <= 1 / 1.25 + 1e-9 && frame.gain >= 1 / 1.8 - 1e-9))
          << frame.gain;
    }
    for (const Occluder& o : frame.occluders) {
      EXPECT_GT(o.radius, 0);
      EXPECT_LE(o.opacity, 0.9);
    }
  }
  EXPECT_LE(longest_dark, 2);
  EXPECT_GE(longest_dark, 1);
  // Deterministic in the seed; nothing without rates.
  const std::vector<FrameArtefacts> again = PlanArtefacts(options, 100000, 3);
  for (size_t i = 0; i < plan.size(); ++i) {
    ASSERT_EQ(plan[i].occluders.size(), again[i].occluders.size());
    ASSERT_EQ(plan[i].gain, again[i].gain);
  }
  for (const FrameArtefacts& frame : PlanArtefacts(ArtefactOptions(), 500, 3))
    EXPECT_TRUE(frame.occluders.empty() && frame.gain == 1 && !frame.dark);
}

cv::Mat3b GreyFrame() {
  cv::Mat3b frame(64, 64, cv::Vec3b(90, 100, 110));
  cv::circle(frame, {20, 20}, 3, cv::Scalar(250, 250, 250), cv::FILLED);  // a highlight
  return frame;
}

TEST(ApplyArtefacts, EachArtefactDoesWhatItSays) {
  const Camera camera = Pinhole();
  const cv::Mat1f depth(64, 64, 20.0f);
  const cv::Mat3b frame = GreyFrame();
  const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
  ArtefactOptions none;
  FrameArtefacts events;
  // Near-black.
  events.dark = true;
  EXPECT_LT(cv::mean(ApplyArtefacts(frame, depth, camera, still, none, events, 1))[0], 15);
  // An exposure jump scales the encoded values by gain^(1 / 2.2).
  events = FrameArtefacts();
  events.gain = 1.5;
  EXPECT_NEAR(ApplyArtefacts(frame, depth, camera, still, none, events, 1)(50, 50)[1], 100 * std::pow(1.5, 1 / 2.2), 1);
  // A bubble changes its rim, not what lies far from it.
  events = FrameArtefacts();
  events.occluders.push_back({true, 0.5, 0.5, 0.15, 0.8});
  const cv::Mat3b bubbled = ApplyArtefacts(frame, depth, camera, still, none, events, 1);
  EXPECT_GT(bubbled(32, 32 + 10)[1], 140);  // on the rim (radius 0.15 x 64 = 9.6 px)
  EXPECT_EQ(bubbled(60, 4), frame(60, 4));
  // Highlights blow out: the spot and a halo go to white; the grey stays.
  ArtefactOptions saturation;
  saturation.specular_saturation = 0.01;
  const cv::Mat3b blown = ApplyArtefacts(frame, depth, camera, still, saturation, FrameArtefacts(), 1);
  EXPECT_EQ(blown(20, 20), cv::Vec3b(255, 255, 255));
  EXPECT_GT(blown(20, 25)[0], frame(20, 25)[0]);
  EXPECT_EQ(blown(50, 50), frame(50, 50));
  EXPECT_ERROR_MENTIONS(ApplyArtefacts(frame, cv::Mat1f(32, 32, 1.0f), camera, still, none, events, 1), "size");
  saturation.occlusion_rate = 2;
  EXPECT_ERROR_MENTIONS(saturation.Check("render"), "render", "occlusion_rate");
}

}  // namespace
}  // namespace ddvnb
