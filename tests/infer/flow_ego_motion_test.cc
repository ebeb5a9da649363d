#include "infer/flow_ego_motion.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/se3.h"
#include "infer/ego_motion_eval.h"
#include "tests/infer/tracking_fixture.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// Frames (patient-style unless told) and the true depth along the fixture's path, at the lite nets' 128 px.
struct TexturedCase {
  testing::TrackingCase path;
  Camera camera;
  std::vector<cv::Mat3b> frames;
  std::vector<cv::Mat1f> depth;

  explicit TexturedCase(int frames_count, const Material& material = DrawMaterial("patient", 5), int size_px = 128)
      : path(frames_count), camera(path.camera.Resized(size_px, size_px)) {
    testing::TexturedSequence sequence = testing::RenderTexturedSequence(path, camera, material);
    frames = std::move(sequence.frames);
    depth = std::move(sequence.depth);
  }
  testing::MemoryDepthSource Source() const { return testing::MemoryDepthSource(depth, camera); }
  Eigen::Isometry3d TrueRefFromCur(int ref, int cur) const {
    return RelativePose(path.truth[ref].world_from_cam, path.truth[cur].world_from_cam);
  }
};

// Answers a fixed pose and counts its calls.
class FixedEgoMotion : public EgoMotionSource {
 public:
  explicit FixedEgoMotion(const Eigen::Isometry3d& answer, int* calls) : answer_(answer), calls_(calls) {}
  Eigen::Isometry3d RefFromCur(int, const cv::Mat1f&, int cur_index, DepthSource& depth) override {
    ++*calls_;
    depth.Depth(cur_index);  // as the ego-motion net does
    return answer_;
  }

 private:
  Eigen::Isometry3d answer_;
  int* calls_;
};

Camera SmallCamera() {
  Camera camera;
  camera.width = camera.height = 64;
  camera.fx = camera.fy = 40;
  camera.cx = camera.cy = 31.5;
  return camera;
}

TEST(FlowEgoMotionTest, FollowsTheTrueMotionAlongTheAirway) {
  const TexturedCase c(31);
  FlowEgoMotion flow(c.frames, c.camera, cv::Mat1b(), FlowEgoMotionOptions());
  testing::MemoryDepthSource memory = c.Source();
  testing::CountingDepthSource depth(memory);
  // Loops of 10 frames as the tracker pairs them; the scope advances 2.0-4.1 mm a loop here.
  double error_mm = 0, still_error_mm = 0, axial_error_mm = 0, rotation_error_deg = 0;
  for (int ref : {0, 10, 20}) {
    for (int cur = ref + 1; cur <= ref + 10; ++cur) {
      const Eigen::Isometry3d estimate = flow.RefFromCur(ref, c.depth[ref], cur, depth);
      if (cur != ref + 10) continue;
      const Eigen::Isometry3d truth = c.TrueRefFromCur(ref, cur);
      error_mm += (estimate.translation() - truth.translation()).norm();
      still_error_mm += truth.translation().norm();
      axial_error_mm += std::abs(estimate.translation().z() - truth.translation().z());
      rotation_error_deg += Eigen::AngleAxisd((truth.inverse() * estimate).linear()).angle() * 180 / M_PI;
    }
  }
  // Flow on the raw grey levels, held back by the shading that moves with the scope, finds 0.9 of 1.9 mm.
  EXPECT_LT(error_mm, 0.3 * still_error_mm);
  EXPECT_LT(axial_error_mm, 0.1 * still_error_mm);
  EXPECT_LT(rotation_error_deg / 3, 2.0);
  EXPECT_GT(flow.Stats().mean_inliers, 30);
  // Following the texture needs no depth but the reference's, which the caller gives.
  EXPECT_TRUE(depth.asked.empty());
}

// Loops of 10 frames from frames 0, 10 and 20 as the tracker pairs them: each loop's end, the error there (mm,
// summed), the motion it is of, and the share of the axial motion followed (mean).
struct LoopEnds {
  std::vector<Eigen::Isometry3d> ends;
  double error_mm = 0, motion_mm = 0, along = 0;
};
LoopEnds FollowLoops(const TexturedCase& c, FlowEgoMotion& flow) {
  testing::MemoryDepthSource depth = c.Source();
  LoopEnds loops;
  for (int ref : {0, 10, 20}) {
    Eigen::Isometry3d estimate;
    for (int cur = ref + 1; cur <= ref + 10; ++cur) estimate = flow.RefFromCur(ref, c.depth[ref], cur, depth);
    const Eigen::Isometry3d truth = c.TrueRefFromCur(ref, ref + 10);
    loops.ends.push_back(estimate);
    loops.error_mm += (estimate.translation() - truth.translation()).norm();
    loops.motion_mm += truth.translation().norm();
    loops.along += estimate.translation().z() / truth.translation().z() / 3;
  }
  return loops;
}

// The share of the last solve's inliers that must hold, as docs/tuning.md measured it.
constexpr double kHeldInliers = 0.5;

// Within a loop a frame is solved from the last solve's inliers where they hold, and RANSAC's samples, solved every
// frame, find no better.
TEST(FlowEgoMotionTest, TheLastSolvesInliersFollowAsWellAsRansac) {
  const TexturedCase c(31);
  FlowEgoMotionOptions options;
  options.held_inliers = kHeldInliers;
  FlowEgoMotion ransac(c.frames, c.camera, cv::Mat1b(), FlowEgoMotionOptions()),
      held(c.frames, c.camera, cv::Mat1b(), options);
  const LoopEnds by_ransac = FollowLoops(c, ransac), by_held = FollowLoops(c, held);
  EXPECT_EQ(ransac.Stats().held, 0);
  EXPECT_GT(held.Stats().held, 27 / 2);  // of the 27 frames after a loop's first
  EXPECT_LT(by_held.error_mm, 1.2 * by_ransac.error_mm + 0.02 * by_ransac.motion_mm);
}

// From frame 25 on, the right half of each frame shows what it showed three frames earlier: the flow follows it
// (the texture moves on), but those corners no longer fit the scope's motion, and the last solve's inliers do not
// hold. RANSAC solves frame 25 again, and the frames of the break are found about as well as by RANSAC every frame.
TEST(FlowEgoMotionTest, AConsensusThatBreaksIsSolvedByRansacAgain) {
  TexturedCase c(31);
  const int half = c.frames[0].cols / 2;
  for (int k = 30; k >= 25; --k)  // from the last, so that each copies a frame as rendered
    c.frames[k - 3].colRange(half, c.frames[k].cols).copyTo(c.frames[k].colRange(half, c.frames[k].cols));
  // The mean error over frames 25-30 of the loop from frame 20; `held_solves`: after each of its frames.
  const auto break_error = [&](double held_inliers, std::vector<int>* held_solves) {
    FlowEgoMotionOptions options;
    options.held_inliers = held_inliers;
    FlowEgoMotion flow(c.frames, c.camera, cv::Mat1b(), options);
    testing::MemoryDepthSource depth = c.Source();
    double error_mm = 0;
    for (int cur = 21; cur <= 30; ++cur) {
      const Eigen::Isometry3d estimate = flow.RefFromCur(20, c.depth[20], cur, depth);
      held_solves->push_back(flow.Stats().held);
      if (cur >= 25) error_mm += (estimate.translation() - c.TrueRefFromCur(20, cur).translation()).norm() / 6;
    }
    return error_mm;
  };
  std::vector<int> none, held_solves;
  const double ransac_mm = break_error(0, &none), held_mm = break_error(kHeldInliers, &held_solves);
  EXPECT_EQ(held_solves[24 - 21], 3);  // frames 22-24
  EXPECT_EQ(held_solves[25 - 21], 3) << "frame 25 was solved from the inliers that no longer hold";
  // Measured: 0.66 mm held, 0.59 by RANSAC every frame, over a motion of 2.0-4.1 mm.
  EXPECT_LT(held_mm, 1.3 * ransac_mm + 0.05);
  EXPECT_LT(held_mm, 0.25 * c.TrueRefFromCur(20, 30).translation().norm());
}

// The frames through a video coder (`codec`'s FourCC: as a video processor records them) and back, each then
// taken to `size_px` as the tracker prepares them.
std::vector<cv::Mat3b> CodedVideo(const std::vector<cv::Mat3b>& frames, int size_px, const char* codec) {
  const testing::TempDir dir;
  const std::string path = dir.Path("coded.mp4");
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), 30, frames[0].size());
    EXPECT_TRUE(writer.isOpened());
    for (const cv::Mat3b& frame : frames) writer.write(frame);
  }
  cv::VideoCapture reader(path);
  std::vector<cv::Mat3b> decoded;
  for (cv::Mat frame; reader.read(frame);) {
    cv::Mat resized;
    cv::resize(frame, resized, cv::Size(size_px, size_px), 0, 0, cv::INTER_AREA);
    decoded.push_back(resized);
  }
  EXPECT_EQ(decoded.size(), frames.size());
  return decoded;
}

// A coded video moves its finest detail less than the scene moved (H.264 at libx264's defaults: 0.4 of the motion
// in the finest band of a simulated procedure, 0.9 at 3-6 px; docs/performance.md), so the flow on it falls short;
// smoothing the grey levels first (`presmooth_px`) follows it closer, at a cost on clean frames.
TEST(FlowEgoMotionTest, FollowsACodedVideoCloserWhenTheGreyLevelsAreSmoothed) {
  const TexturedCase c(61), big(61, DrawMaterial("patient", 5), 256);
  const auto loop_error = [&](const std::vector<cv::Mat3b>& frames, double presmooth_px, double* motion_mm) {
    FlowEgoMotionOptions options;
    options.presmooth_px = presmooth_px;
    FlowEgoMotion flow(frames, c.camera, cv::Mat1b(), options);
    testing::MemoryDepthSource depth = c.Source();
    const EgoMotionEvalSummary summary =
        EvaluateEgoMotion(flow, depth, c.path.truth, 61, *c.path.renderer, c.camera, 10);
    *motion_mm = summary.motion_mm;
    return summary.error_mm;
  };
  const double presmooth_px = 1;  // configs/lite/track-flow.yaml's advice for a coded video
  double motion_mm = 0;
  // Measured over 22.3 mm of six loops, unsmoothed / smoothed: MPEG-4 part 2 2.89 / 1.90 mm, H.264 3.57 / 2.63 mm;
  // the frames as rendered 1.54 / 2.26 mm.
  for (const char* codec : {"mp4v", "avc1"}) {
    const std::vector<cv::Mat3b> coded = CodedVideo(big.frames, 128, codec);
    const double raw = loop_error(coded, 0, &motion_mm), smoothed = loop_error(coded, presmooth_px, &motion_mm);
    EXPECT_LT(smoothed, 0.8 * raw) << codec;
    EXPECT_LT(smoothed, 0.13 * motion_mm) << codec;
  }
  EXPECT_LT(loop_error(c.frames, presmooth_px, &motion_mm), 0.12 * motion_mm);
}

// A live feed's store: the frames but those it dropped (Frame() on one of those is an Error).
class FeedWithDrops : public FrameStore {
 public:
  FeedWithDrops(std::vector<cv::Mat3b> frames, std::vector<int> dropped)
      : frames_(std::move(frames)), dropped_(std::move(dropped)) {}
  bool Has(int index) const override {
    return frames_.Has(index) && std::find(dropped_.begin(), dropped_.end(), index) == dropped_.end();
  }
  cv::Mat3b Frame(int index) const override {
    if (!Has(index)) throw Error(Cat("frame ", index, " was dropped"));
    return frames_.Frame(index);
  }
  int Count() const override { return frames_.Count(); }

 private:
  RecordedFrames frames_;
  std::vector<int> dropped_;
};

// Frames a live feed dropped are followed over, from the frame before to the one after, about as well as every frame.
TEST(FlowEgoMotionTest, FollowsOverTheFramesALiveFeedDropped) {
  const TexturedCase c(31);
  const std::vector<int> dropped = {2, 3, 5, 6, 7, 12, 14, 15, 16, 22, 23, 24, 25, 27};
  const auto loop_errors = [&](const std::vector<int>& missing, double* motion_mm) {
    FlowEgoMotion flow(std::make_shared<FeedWithDrops>(c.frames, missing), c.camera, cv::Mat1b(),
                       FlowEgoMotionOptions());
    testing::MemoryDepthSource depth = c.Source();
    double error_mm = 0;
    *motion_mm = 0;
    for (int ref : {0, 10, 20}) {
      Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
      for (int cur = ref + 1; cur <= ref + 10; ++cur)
        if (std::find(missing.begin(), missing.end(), cur) == missing.end())
          estimate = flow.RefFromCur(ref, c.depth[ref], cur, depth);
      const Eigen::Isometry3d truth = c.TrueRefFromCur(ref, ref + 10);
      error_mm += (estimate.translation() - truth.translation()).norm();
      *motion_mm += truth.translation().norm();
    }
    return error_mm;
  };
  double motion_mm = 0;
  const double every_frame = loop_errors({}, &motion_mm);
  const double with_drops = loop_errors(dropped, &motion_mm);
  EXPECT_LT(with_drops, 0.3 * motion_mm);
  EXPECT_LT(with_drops, 1.5 * every_frame + 0.05 * motion_mm);
}

// Withdrawal is as common as insertion: the same frames in reverse order are a scope pulled back while it still
// looks ahead, and flow must follow them as well as it follows the scope pushed in.
TEST(FlowEgoMotionTest, FollowsAWithdrawalAsWellAsAnInsertion) {
  const TexturedCase c(61);
  const auto loop_error = [&](bool withdrawn, double* motion_mm) {
    const auto at = [&](int i) { return withdrawn ? 60 - i : i; };
    std::vector<cv::Mat3b> frames;
    std::vector<cv::Mat1f> depth;
    for (int i = 0; i <= 60; ++i) frames.push_back(c.frames[at(i)]), depth.push_back(c.depth[at(i)]);
    FlowEgoMotion flow(frames, c.camera, cv::Mat1b(), FlowEgoMotionOptions());
    testing::MemoryDepthSource source(depth, c.camera);
    double error_mm = 0;
    *motion_mm = 0;
    for (int ref = 0; ref < 60; ref += 10) {
      Eigen::Isometry3d estimate;
      for (int cur = ref + 1; cur <= ref + 10; ++cur) estimate = flow.RefFromCur(ref, depth[ref], cur, source);
      const Eigen::Isometry3d truth = c.TrueRefFromCur(at(ref), at(ref + 10));
      error_mm += (estimate.translation() - truth.translation()).norm();
      *motion_mm += truth.translation().norm();
    }
    return error_mm;
  };
  double in_mm = 0, out_mm = 0;
  const double in_error = loop_error(false, &in_mm), out_error = loop_error(true, &out_mm);
  // Measured: 1.95 mm in and 2.59 mm out over 22.3 mm of six loops.
  EXPECT_NEAR(out_mm, in_mm, 1e-9);
  EXPECT_LT(out_error, 0.2 * out_mm);
  EXPECT_LT(out_error, 1.5 * in_error + 0.02 * in_mm);
}

// A scope's image is round: black beyond its rim, which stands still while the wall streams outward past it as the
// scope advances, and is the strongest edge in the frame. Within the mask the flow must follow as closely as it
// follows the whole frames, and what lies beyond the rim must not count.
TEST(FlowEgoMotionTest, FollowsWithinTheScopeMaskAsWellAsTheWholeFrame) {
  const TexturedCase c(31);
  cv::Mat1b mask(c.camera.height, c.camera.width, uchar(0));
  cv::circle(mask, cv::Point(64, 64), 56, cv::Scalar(255), cv::FILLED);
  std::vector<cv::Mat3b> masked;
  for (const cv::Mat3b& frame : c.frames) {
    masked.emplace_back(frame.size(), cv::Vec3b(0, 0, 0));
    frame.copyTo(masked.back(), mask);
  }
  const auto follow = [&](const std::vector<cv::Mat3b>& frames, const cv::Mat1b& scope) {
    FlowEgoMotion flow(frames, c.camera, scope, FlowEgoMotionOptions());
    return FollowLoops(c, flow);
  };
  const LoopEnds whole = follow(c.frames, cv::Mat1b()), within = follow(masked, mask);
  // Measured over the three loops' 10.1 mm: the whole frames (corners out to the image's corners, where the axial
  // motion moves them most) 0.35 mm off, 0.98 of the axial motion followed; within the mask 0.89 mm and 0.97. With
  // the rim and what lies beyond it in the texture the flow follows, 1.44 mm and 0.96 within the mask, and 1.15 mm
  // on the whole frames with the same mask.
  EXPECT_LT(within.error_mm, 0.11 * within.motion_mm);
  EXPECT_LT(whole.error_mm, within.error_mm);
  EXPECT_NEAR(within.along, whole.along, 0.02);
  const LoopEnds beyond = follow(c.frames, mask);
  for (int loop = 0; loop < 3; ++loop) EXPECT_TRUE(beyond.ends[loop].isApprox(within.ends[loop], 1e-9)) << loop;
}

// A faint texture (a few grey levels, as on a silicone phantom) sliding sideways by `step_px` a frame under a
// vignetting that stands still, with fresh sensor noise on each frame: what a scope moving sideways over a flat
// wall sees.
std::vector<cv::Mat3b> SlidingFaintTexture(int frames_count, double step_px, int size_px) {
  cv::Mat1f canvas(size_px, size_px + int(std::ceil(step_px * frames_count)) + 8);
  cv::RNG rng(11);
  rng.fill(canvas, cv::RNG::NORMAL, 0, 1);
  cv::GaussianBlur(canvas, canvas, cv::Size(), 1.5);
  canvas *= 4 / std::sqrt(cv::mean(canvas.mul(canvas))[0]);  // 4 grey levels rms
  std::vector<cv::Mat3b> frames;
  const double half_diagonal2 = size_px * size_px / 2.0, center = (size_px - 1) / 2.0;
  for (int k = 0; k < frames_count; ++k) {
    // Frame k shows the canvas from column step_px * k on: the texture moves left by step_px a frame.
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, step_px * k, 0, 1, 0);
    cv::Mat1f view, noise(size_px, size_px);
    cv::warpAffine(canvas, view, shift, cv::Size(size_px, size_px), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    rng.fill(noise, cv::RNG::NORMAL, 0, 1);
    cv::Mat1b gray(size_px, size_px);
    for (int v = 0; v < size_px; ++v)
      for (int u = 0; u < size_px; ++u) {
        const double r2 = ((u - center) * (u - center) + (v - center) * (v - center)) / half_diagonal2;
        gray(v, u) = cv::saturate_cast<uchar>((190 + view(v, u)) * (1 - 0.35 * r2) + noise(v, u));
      }
    cv::Mat3b frame;
    cv::cvtColor(gray, frame, cv::COLOR_GRAY2BGR);
    frames.push_back(frame);
  }
  return frames;
}

// The wall's texture moves and the vignetting does not: the corners near the border must follow the first.
TEST(FlowEgoMotionTest, FollowsAFaintTextureUnderAVignettingThatStandsStill) {
  Camera camera;
  camera.width = camera.height = 128;
  camera.fx = camera.fy = 50;
  camera.cx = camera.cy = 63.5;
  const double step_px = 1.2, wall_mm = 20;
  const std::vector<cv::Mat3b> frames = SlidingFaintTexture(11, step_px, 128);
  const std::vector<cv::Mat1f> depth(frames.size(), cv::Mat1f(128, 128, float(wall_mm)));
  testing::MemoryDepthSource memory(depth, camera);
  FlowEgoMotion flow(frames, camera, cv::Mat1b(), FlowEgoMotionOptions());
  Eigen::Isometry3d estimate;
  for (int cur = 1; cur <= 10; ++cur) estimate = flow.RefFromCur(0, depth[0], cur, memory);
  // The texture moving left is the camera moving right (+x) by step_px * wall / fx a frame.
  const double true_mm = 10 * step_px * wall_mm / camera.fx;  // 4.8 mm
  // Measured: 0.004 mm off. With the texture's blur extending the image by mirroring, 0.020 mm.
  EXPECT_NEAR(estimate.translation().x(), true_mm, 0.002 * true_mm);
  EXPECT_LT(std::hypot(estimate.translation().y(), estimate.translation().z()), 0.05 * true_mm);
}

TEST(FlowEgoMotionTest, FramesThatLoseTheTextureGoOnAtTheLoopsRate) {
  TexturedCase c(31);
  // A loop from frame 20, where the scope has reached a nearly steady speed (0.40-0.42 mm a frame), whose texture
  // is gone after frame 25 (a blurred or washed-out stretch): frames 26-30 are one grey.
  for (int k = 26; k <= 30; ++k) c.frames[k] = cv::Mat3b(c.frames[k].size(), cv::Vec3b(90, 90, 90));
  FlowEgoMotion flow(c.frames, c.camera, cv::Mat1b(), FlowEgoMotionOptions());
  testing::MemoryDepthSource depth = c.Source();
  Eigen::Isometry3d solved, extrapolated;
  for (int cur = 21; cur <= 30; ++cur) {
    const Eigen::Isometry3d estimate = flow.RefFromCur(20, c.depth[20], cur, depth);
    if (cur == 25) solved = estimate;
    if (cur == 30) extrapolated = estimate;
  }
  EXPECT_EQ(flow.Stats().fallbacks, 5);
  // Twice the motion of frame 25: slerp and lerp from the identity, at constant velocity.
  const Eigen::Isometry3d twice = InterpolatePose(Eigen::Isometry3d::Identity(), solved, 2.0);
  EXPECT_TRUE(extrapolated.isApprox(twice, 1e-9));
  EXPECT_NEAR(Eigen::AngleAxisd(twice.linear()).angle(), 2 * Eigen::AngleAxisd(solved.linear()).angle(), 1e-9);
  // So frame 30 is found, where the motion of frame 25, held, is half of it.
  const Eigen::Vector3d truth = c.TrueRefFromCur(20, 30).translation();
  EXPECT_LT((extrapolated.translation() - truth).norm(), 0.15 * truth.norm());
  EXPECT_GT((solved.translation() - truth).norm(), 0.4 * truth.norm());
}

TEST(FlowEgoMotionTest, CornersLostOnTheWayAreReplacedWithTheCarriedDepth) {
  TexturedCase c(31);
  // Frame 22 of the loop from frame 20 keeps its texture on its left quarter only (a flare over the rest): the
  // corners elsewhere are lost, and the loop's last frames have a quarter of the view to go on without new ones.
  c.frames[22].colRange(30, c.frames[22].cols).setTo(cv::Vec3b(90, 90, 90));
  testing::MemoryDepthSource depth = c.Source();
  const auto error_at_30 = [&](int top_up_below, double* mean_inliers) {
    FlowEgoMotionOptions options;
    options.top_up_below = top_up_below;
    FlowEgoMotion flow(c.frames, c.camera, cv::Mat1b(), options);
    Eigen::Isometry3d estimate;
    for (int cur = 21; cur <= 30; ++cur) estimate = flow.RefFromCur(20, c.depth[20], cur, depth);
    *mean_inliers = flow.Stats().mean_inliers;
    return (estimate.translation() - c.TrueRefFromCur(20, 30).translation()).norm();
  };
  const double motion_mm = c.TrueRefFromCur(20, 30).translation().norm();  // 4.1 mm
  double inliers_kept = 0, inliers_topped_up = 0;
  const double without_mm = error_at_30(0, &inliers_kept);
  const double with_mm = error_at_30(FlowEgoMotionOptions().top_up_below, &inliers_topped_up);
  // Measured (smooth shading): 0.97 mm without, 0.64 with (most of it the pose at frame 22, which the new corners
  // inherit); on flat-shaded frames, whose facets add corners, 1.36 and 0.34.
  EXPECT_GT(without_mm, 0.2 * motion_mm);
  EXPECT_LT(with_mm, 0.25 * motion_mm);
  EXPECT_LT(with_mm, 0.75 * without_mm);
  EXPECT_GT(inliers_topped_up, 1.3 * inliers_kept);
}

// The depth carried from frame 20 to a pose moved sideways, forwards and turned is what the renderer sees there, but
// where that pose sees what frame 20 did not, or deeper than the corners are followed. (Along a tube's axis alone
// the depth at a pixel hardly changes: the motion has to turn and shift.)
TEST(FlowEgoMotionTest, CarriedDepthIsTheDepthSeenThere) {
  const TexturedCase c(31);
  const double max_depth_mm = FlowEgoMotionOptions().max_depth_mm;
  Eigen::Isometry3d ref_from_cur = Eigen::Isometry3d::Identity();
  ref_from_cur.translate(Eigen::Vector3d(1.0, -0.5, 2.0))
      .rotate(Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitY()));
  const cv::Mat1f seen = c.path.renderer->RenderDepth(c.camera, c.path.truth[20].world_from_cam * ref_from_cur);
  const cv::Mat1f carried = DepthCarriedTo(c.depth[20], c.camera, ref_from_cur.inverse(), max_depth_mm);
  std::vector<double> relative_errors;
  int near_pixels = 0;
  for (int v = 0; v < carried.rows; ++v) {
    for (int u = 0; u < carried.cols; ++u) {
      const float truth = seen(v, u);
      if (truth > 0 && truth < 0.8 * max_depth_mm) ++near_pixels;
      if (carried(v, u) > 0) relative_errors.push_back(std::abs(carried(v, u) - truth) / truth);
    }
  }
  ASSERT_GT(near_pixels, 1000);
  EXPECT_GT(relative_errors.size(), 0.9 * near_pixels);  // the near wall has no holes
  std::sort(relative_errors.begin(), relative_errors.end());
  EXPECT_LT(relative_errors[relative_errors.size() / 2], 0.01);
  EXPECT_LT(relative_errors[relative_errors.size() * 9 / 10], 0.05);
}

TEST(FlowEgoMotionTest, FeaturelessFramesAskTheFallback) {
  const Camera camera = SmallCamera();
  const std::vector<cv::Mat3b> frames(3, cv::Mat3b(64, 64, cv::Vec3b(90, 90, 90)));
  const cv::Mat1f depth(64, 64, 10.0f);
  testing::MemoryDepthSource memory(std::vector<cv::Mat1f>(3, depth), camera);
  testing::CountingDepthSource counting(memory);
  Eigen::Isometry3d answer = Eigen::Isometry3d::Identity();
  answer.translation() = Eigen::Vector3d(0, 0, 1.5);
  int calls = 0;
  FlowEgoMotion flow(frames, camera, cv::Mat1b(), FlowEgoMotionOptions(),
                     std::make_unique<FixedEgoMotion>(answer, &calls));
  EXPECT_TRUE(flow.RefFromCur(0, depth, 1, counting).isApprox(answer));
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(flow.Stats().fallbacks, 1);
  EXPECT_EQ(counting.asked, (std::map<int, int>{{1, 1}}));  // the fallback was given the depth source
  FlowEgoMotion alone(frames, camera, cv::Mat1b(), FlowEgoMotionOptions());
  EXPECT_TRUE(alone.RefFromCur(0, depth, 2, memory).isApprox(Eigen::Isometry3d::Identity()));
}

// A plane is its own local plane, up to the border, where any blur that extends the image is off by the slope.
TEST(LocalPlaneFitTest, APlaneComesBackWholeUpToTheBorder) {
  cv::Mat1f plane(40, 50);
  for (int v = 0; v < plane.rows; ++v)
    for (int u = 0; u < plane.cols; ++u) plane(v, u) = float(100 + 2.0 * u - 1.5 * v);
  const cv::Mat1f fitted = LocalPlaneFit(plane.size(), 3).Apply(plane);
  EXPECT_LT(cv::norm(fitted, plane, cv::NORM_INF), 1e-3);
  for (const int border : {cv::BORDER_REFLECT_101, cv::BORDER_REPLICATE}) {
    cv::Mat1f blurred;
    cv::GaussianBlur(plane, blurred, cv::Size(), 3, 0, border);
    EXPECT_GT(std::abs(blurred(20, 0) - plane(20, 0)), 2);
    EXPECT_LT(std::abs(blurred(20, 25) - plane(20, 25)), 1e-3);
  }
}

// The least-squares plane's value at `pixel`, fitted pixel by pixel with Gaussian weights out to 3 sigma to the
// pixels of `image` (inside `inside`, where given).
double NaivePlaneFit(const cv::Mat1f& image, cv::Point pixel, double sigma_px, const cv::Mat1b& inside = cv::Mat1b()) {
  const int radius = int(std::ceil(3 * sigma_px));
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
  for (int dv = -radius; dv <= radius; ++dv)
    for (int du = -radius; du <= radius; ++du) {
      const int u = pixel.x + du, v = pixel.y + dv;
      if (u < 0 || v < 0 || u >= image.cols || v >= image.rows || (!inside.empty() && !inside(v, u))) continue;
      const double weight = std::exp(-(du * du + dv * dv) / (2 * sigma_px * sigma_px));
      const Eigen::Vector3d basis(1, du, dv);
      normal += weight * basis * basis.transpose();
      moments += weight * image(v, u) * basis;
    }
  return normal.ldlt().solve(moments)(0);
}

// At a corner, on an edge and inside, the least-squares plane fitted pixel by pixel to a random image.
TEST(LocalPlaneFitTest, IsTheWeightedFitOfThePixelsInside) {
  cv::Mat1f image(30, 36);
  cv::RNG rng(7);
  rng.fill(image, cv::RNG::UNIFORM, 0, 255);
  const double sigma_px = 2.5;
  const cv::Mat1f fitted = LocalPlaneFit(image.size(), sigma_px).Apply(image);
  for (const cv::Point pixel : {cv::Point(0, 0), cv::Point(35, 12), cv::Point(3, 29), cv::Point(17, 15)}) {
    EXPECT_NEAR(fitted(pixel), NaivePlaneFit(image, pixel, sigma_px), 1e-3) << pixel;
  }
  EXPECT_THROW(LocalPlaneFit(cv::Size(36, 31), sigma_px).Apply(image), Error);
}

// With a mask the fit is of the pixels inside it alone (a naive loop beside the separable sums), whatever lies
// outside; a pixel whose neighbourhood inside is a line has no slope, and gets the weighted mean.
TEST(LocalPlaneFitTest, IsTheWeightedFitOfThePixelsInsideTheMask) {
  cv::Mat1f image(40, 40);
  cv::RNG rng(8);
  rng.fill(image, cv::RNG::UNIFORM, 0, 255);
  cv::Mat1b inside(image.size(), uchar(0));
  cv::circle(inside, cv::Point(15, 15), 11, cv::Scalar(255), cv::FILLED);
  inside(37, 37) = 255;  // an island of one pixel: its neighbourhood inside is itself
  const double sigma_px = 2.5;
  const LocalPlaneFit fit(image.size(), sigma_px, inside);
  const cv::Mat1f fitted = fit.Apply(image);
  cv::Mat1f scrambled(image.size());
  rng.fill(scrambled, cv::RNG::UNIFORM, 0, 255);
  image.copyTo(scrambled, inside);
  EXPECT_LT(cv::norm(fit.Apply(scrambled), fitted, cv::NORM_INF, inside), 1e-3);
  for (const cv::Point pixel : {cv::Point(15, 5), cv::Point(25, 15), cv::Point(8, 22), cv::Point(15, 15)}) {
    ASSERT_TRUE(inside(pixel)) << pixel;
    EXPECT_NEAR(fitted(pixel), NaivePlaneFit(image, pixel, sigma_px, inside), 1e-3) << pixel;
  }
  EXPECT_NEAR(fitted(37, 37), image(37, 37), 1e-3);
  EXPECT_THROW(LocalPlaneFit(image.size(), sigma_px, cv::Mat1b(39, 40, uchar(255))), Error);
}

TEST(FlowEgoMotionTest, SizesThatDoNotMatchTheCameraAreErrors) {
  const Camera camera = SmallCamera();
  const std::vector<cv::Mat3b> frames(2, cv::Mat3b(64, 64, cv::Vec3b(90, 90, 90)));
  EXPECT_THROW(FlowEgoMotion({cv::Mat3b(32, 32)}, camera, cv::Mat1b(), FlowEgoMotionOptions()), Error);
  EXPECT_THROW(FlowEgoMotion(frames, camera, cv::Mat1b(32, 32, uchar(255)), FlowEgoMotionOptions()), Error);
  FlowEgoMotion flow(frames, camera, cv::Mat1b(), FlowEgoMotionOptions());
  testing::MemoryDepthSource depth(std::vector<cv::Mat1f>(2, cv::Mat1f(64, 64, 10.0f)), camera);
  EXPECT_THROW(flow.RefFromCur(0, cv::Mat1f(32, 32, 10.0f), 1, depth), Error);
  EXPECT_THROW(flow.RefFromCur(1, cv::Mat1f(64, 64, 10.0f), 2, depth), Error);
  FlowEgoMotionOptions options;
  options.min_inliers = 3;
  EXPECT_THROW(options.Check(), InvalidOptions);
  options = FlowEgoMotionOptions();
  options.window_px = 10;
  EXPECT_THROW(options.Check(), InvalidOptions);
  // A texture scale of nothing would divide by zero in the plane fit's weights: refused before it is built.
  options = FlowEgoMotionOptions();
  options.texture_sigma_px = 0;
  EXPECT_THROW(FlowEgoMotion(frames, camera, cv::Mat1b(), options), InvalidOptions);
  options = FlowEgoMotionOptions();
  options.presmooth_px = -1;
  EXPECT_THROW(FlowEgoMotion(frames, camera, cv::Mat1b(), options), InvalidOptions);
  options = FlowEgoMotionOptions();
  options.held_inliers = 1.5;  // a share
  EXPECT_THROW(FlowEgoMotion(frames, camera, cv::Mat1b(), options), InvalidOptions);
}

}  // namespace
}  // namespace ddvnb
