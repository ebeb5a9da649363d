#include "infer/tracker.h"

#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "core/config.h"
#include "core/se3.h"
#include "core/trajectory_metrics.h"
#include "infer/sources.h"
#include "tests/infer/tracking_fixture.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

Trajectory ToTrajectory(const TrackSummary& summary, const Trajectory& truth) {
  Trajectory out;
  for (size_t i = 0; i < summary.frames.size(); ++i) out.push_back({truth[i].timestamp_s, summary.frames[i].world_from_cam});
  return out;
}

class TrackerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new testing::TrackingCase(90); }
  static void TearDownTestSuite() { delete scene_; }
  static testing::TrackingCase* scene_;

  TrajectoryMetrics Run(const std::string& mode, EgoMotionSource* ego, const std::string& schedule = "offline",
                        double axial_correction = 1, double roll_correction = 1, double axial_sharpness = 0) {
    TrackerOptions options;
    options.mode = mode;
    options.axial_correction = axial_correction;
    options.axial_sharpness = axial_sharpness;
    options.roll_correction = roll_correction;
    options.m = 10;
    options.schedule = schedule;
    options.overlap = overlap_;
    testing::MemoryDepthSource source = scene_->Source();
    const TrackSummary summary = Track(source, ego, *scene_->renderer, scene_->truth[0].world_from_cam, options);
    EXPECT_EQ(summary.frames.size(), scene_->truth.size());
    last_ = summary;
    return EvaluateTrajectory(scene_->truth, ToTrajectory(summary, scene_->truth));
  }
  TrackSummary last_;
  bool overlap_ = true;
};
testing::TrackingCase* TrackerTest::scene_ = nullptr;

TEST_F(TrackerTest, RegistrationOnlyTracksTrueDepth) {
  const TrajectoryMetrics metrics = Run("r", nullptr);
  EXPECT_LT(metrics.ate_mean_mm, 1.0) << metrics.Table();
  EXPECT_EQ(last_.lost_frames, 0);
}

TEST_F(TrackerTest, DualLoopWithExactRelativePoses) {
  OracleEgoMotion oracle(scene_->truth);
  const TrajectoryMetrics metrics = Run("er", &oracle);
  EXPECT_LT(metrics.ate_mean_mm, 1.0) << metrics.Table();
  EXPECT_EQ(last_.registrations, 8);  // at frames 10, 20, ..., 80
  EXPECT_TRUE(last_.frames[10].registered);
  EXPECT_FALSE(last_.frames[11].registered);
}

TEST_F(TrackerTest, EgoMotionDriftsAndRegistrationCorrectsIt) {
  // A bias of 0.15 mm and 0.2 deg per frame: ego-motion alone accumulates it, the dual loop resets it every m.
  Vector6d bias;
  bias << 0.15, 0.0, 0.0, 0.0, 0.2 * M_PI / 180, 0.0;
  OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
  const TrajectoryMetrics drift = Run("e", &biased);
  const TrajectoryMetrics corrected = Run("er", &biased);
  EXPECT_GT(drift.ate_max_mm, 5.0) << drift.Table();
  EXPECT_LT(corrected.ate_mean_mm, 0.5 * drift.ate_mean_mm) << corrected.Table();
  // Between corrections the error can reach about two loops of bias (the unrefined reference carries one):
  // 2 x 10 x 0.15 mm plus the rotation's share; it must not grow along the sequence as the drift does.
  EXPECT_LT(corrected.ate_max_mm, 4.0) << corrected.Table();
  EXPECT_GT(drift.ate_max_mm, 2 * corrected.ate_max_mm);
}

TEST_F(TrackerTest, WithoutTheAxialCorrectionRegistrationFixesAllButTheStepAlongTheOpticalAxis) {
  Vector6d sideways, forwards;
  sideways << 0.15, 0.0, 0.0, 0.0, 0.0, 0.0;
  forwards << 0.0, 0.0, 0.15, 0.0, 0.0, 0.0;
  OracleEgoMotion drifting_sideways(scene_->truth, PoseFromVector(sideways));
  OracleEgoMotion drifting_forwards(scene_->truth, PoseFromVector(forwards));
  const TrajectoryMetrics sideways_drift = Run("e", &drifting_sideways);
  const TrajectoryMetrics sideways_kept = Run("er", &drifting_sideways, "offline", 0);
  EXPECT_LT(sideways_kept.ate_mean_mm, 0.5 * sideways_drift.ate_mean_mm) << sideways_kept.Table();
  const TrajectoryMetrics forwards_drift = Run("e", &drifting_forwards);
  const TrajectoryMetrics forwards_corrected = Run("er", &drifting_forwards, "offline", 1);
  const TrajectoryMetrics forwards_kept = Run("er", &drifting_forwards, "offline", 0);
  EXPECT_LT(forwards_corrected.ate_mean_mm, 0.5 * forwards_drift.ate_mean_mm) << forwards_corrected.Table();
  // The camera looks along the airway, so the forward drift stays, bent a little by the path's turns.
  EXPECT_GT(forwards_kept.ate_mean_mm, 0.7 * forwards_drift.ate_mean_mm) << forwards_kept.Table();
  EXPECT_GT(forwards_kept.ate_mean_mm, 2 * forwards_corrected.ate_mean_mm);
}

// Each registered frame records registration's step from its guess and the share of its axial step taken. A
// forward drift of 1.5 mm a loop: corrected in full, every step is back along the axis by about a loop's drift and
// all of it is taken; with a tenth taken, the drift left over accumulates and the steps grow loop by loop.
TEST_F(TrackerTest, EachRegistrationRecordsItsStepAndTheShareTaken) {
  Vector6d forwards;
  forwards << 0.0, 0.0, 0.15, 0.0, 0.0, 0.0;
  OracleEgoMotion drifting_forwards(scene_->truth, PoseFromVector(forwards));
  const auto registered = [&] {
    std::vector<FrameResult> frames;
    for (const FrameResult& f : last_.frames)
      if (f.registered) frames.push_back(f);
    return frames;
  };
  Run("er", &drifting_forwards, "offline", 1);
  const std::vector<FrameResult> full = registered();
  ASSERT_EQ(full.size(), 8u);
  // The first registers the start, which is the truth.
  EXPECT_NEAR(full.front().step_axial_mm, 0, 0.2);
  for (const FrameResult& f : std::vector<FrameResult>(full.begin() + 1, full.end())) {
    EXPECT_LT(f.step_axial_mm, -0.8) << "frame " << f.frame;
    EXPECT_GT(f.step_axial_mm, -2.2) << "frame " << f.frame;
    EXPECT_LT(f.step_lateral_mm, 0.6) << "frame " << f.frame;
    EXPECT_EQ(f.axial_share, 1.0);
  }
  Run("er", &drifting_forwards, "offline", 0.1);
  const std::vector<FrameResult> tenth = registered();
  ASSERT_EQ(tenth.size(), 8u);
  for (const FrameResult& f : tenth) EXPECT_DOUBLE_EQ(f.axial_share, 0.1);
  // 0.9 of each loop's drift stays: the error, and the step that sees it, grow towards ten loops' drift.
  EXPECT_LT(tenth.back().step_axial_mm, 3 * tenth[1].step_axial_mm);
  for (const FrameResult& f : last_.frames) {
    if (!f.registered) {
      EXPECT_EQ(f.axial_share, 0.0) << "frame " << f.frame;
    }
  }
}

// Ego-motion that follows a share of the motion along the optical axis, as flow does (0.96-0.98 of it).
class AxiallyShortEgoMotion : public EgoMotionSource {
 public:
  AxiallyShortEgoMotion(const Trajectory& truth, double share) : oracle_(truth), share_(share) {}
  Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f& ref_depth, int cur_index, DepthSource& depth) override {
    Eigen::Isometry3d ref_from_cur = oracle_.RefFromCur(ref_index, ref_depth, cur_index, depth);
    ref_from_cur.translation().z() *= share_;
    return ref_from_cur;
  }

 private:
  OracleEgoMotion oracle_;
  double share_;
};

// Ego-motion short by 15 % along the axis, a tenth of registration's axial step taken: the lag grows towards ten
// loops' shortfall. Learning the axial scale from the steps brings it towards 1 / 0.85 and the lag down, on the
// advance and on its withdrawal (the same path backwards) alike; the scale stays 1 where it is not learnt and on
// frames before the first registration that holds.
TEST_F(TrackerTest, EgoMotionsAxialScaleIsLearntFromRegistrationsSteps) {
  AxiallyShortEgoMotion short_axially(scene_->truth, 0.85);
  const Trajectory backwards(scene_->truth.rbegin(), scene_->truth.rend());
  testing::MemoryDepthSource withdrawal(std::vector<cv::Mat1f>(scene_->depth.rbegin(), scene_->depth.rend()),
                                        scene_->camera);
  for (const bool advancing : {true, false}) {
    const Trajectory& truth = advancing ? scene_->truth : backwards;
    AxiallyShortEgoMotion short_axially(truth, 0.85);
    const auto track = [&](double rate) {
      TrackerOptions options;
      options.axial_correction = 0.1;
      options.axial_gain_rate = rate;
      testing::MemoryDepthSource source = advancing ? scene_->Source() : withdrawal;
      last_ = Track(source, &short_axially, *scene_->renderer, truth[0].world_from_cam, options);
      EXPECT_EQ(last_.registrations, 8);
      return EvaluateTrajectory(truth, ToTrajectory(last_, truth));
    };
    const TrajectoryMetrics lagging = track(0);
    for (const FrameResult& f : last_.frames) EXPECT_EQ(f.axial_gain, 1.0) << "frame " << f.frame;
    const TrajectoryMetrics learnt = track(0.5);
    EXPECT_LT(learnt.ate_mean_mm, 0.6 * lagging.ate_mean_mm) << advancing << lagging.Table() << learnt.Table();
    for (int i = 0; i <= 20; ++i) EXPECT_EQ(last_.frames[i].axial_gain, 1.0) << "frame " << i;
    EXPECT_GT(last_.frames.back().axial_gain, 1.08) << advancing;
    double highest = 0;
    for (const FrameResult& f : last_.frames) highest = std::max(highest, f.axial_gain);
    EXPECT_LE(highest, 1.25) << advancing;
  }
}

// Towards the carina the match falls off along the axis (AxialSharpness): with axial_sharpness on, the step left to
// ego-motion (axial_correction 0) is taken there after all, and the forward drift goes as with the whole step.
TEST_F(TrackerTest, WhereTheMatchShowsTheAxisItsStepIsTakenAfterAll) {
  Vector6d forwards;
  forwards << 0.0, 0.0, 0.15, 0.0, 0.0, 0.0;
  OracleEgoMotion drifting_forwards(scene_->truth, PoseFromVector(forwards));
  const TrajectoryMetrics corrected = Run("er", &drifting_forwards, "offline", 1);
  const TrajectoryMetrics kept = Run("er", &drifting_forwards, "offline", 0);
  const TrajectoryMetrics seen = Run("er", &drifting_forwards, "offline", 0, 1, 1e-4);
  EXPECT_LT(seen.ate_mean_mm, 0.5 * kept.ate_mean_mm) << seen.Table();
  EXPECT_LT(seen.ate_mean_mm, 1.5 * corrected.ate_mean_mm) << seen.Table() << corrected.Table();
  // A threshold no fall-off reaches leaves the share where axial_correction puts it.
  const TrajectoryMetrics unseen = Run("er", &drifting_forwards, "offline", 0, 1, 1e3);
  EXPECT_NEAR(unseen.ate_mean_mm, kept.ate_mean_mm, 0.05 * kept.ate_mean_mm);
}

// The same for the turn about the optical axis: the bifurcation ahead shows roll, and registration fixes a drifting
// roll unless roll_correction leaves it to ego-motion; the rest of the rotation is corrected either way.
TEST_F(TrackerTest, WithoutTheRollCorrectionRegistrationFixesAllButTheRoll) {
  Vector6d rolling, tilting;
  rolling << 0.0, 0.0, 0.0, 0.0, 0.0, 0.4 * M_PI / 180;
  tilting << 0.0, 0.0, 0.0, 0.0, 0.2 * M_PI / 180, 0.0;
  OracleEgoMotion drifting_roll(scene_->truth, PoseFromVector(rolling));
  OracleEgoMotion drifting_tilt(scene_->truth, PoseFromVector(tilting));
  const TrajectoryMetrics roll_drift = Run("e", &drifting_roll);
  const TrajectoryMetrics roll_corrected = Run("er", &drifting_roll, "offline", 1, 1);
  const TrajectoryMetrics roll_kept = Run("er", &drifting_roll, "offline", 1, 0);
  EXPECT_LT(roll_corrected.roll_mean_deg, 0.5 * roll_drift.roll_mean_deg) << roll_corrected.Table();
  EXPECT_GT(roll_kept.roll_mean_deg, 0.8 * roll_drift.roll_mean_deg) << roll_kept.Table();
  const TrajectoryMetrics tilt_drift = Run("e", &drifting_tilt);
  const TrajectoryMetrics tilt_corrected = Run("er", &drifting_tilt, "offline", 1, 0);
  EXPECT_LT(tilt_corrected.view_direction_mean_deg, 0.5 * tilt_drift.view_direction_mean_deg)
      << tilt_corrected.Table();
}

// Another source's estimates, with the reference depth of every call kept.
class RecordingEgoMotion : public EgoMotionSource {
 public:
  explicit RecordingEgoMotion(EgoMotionSource* source) : source_(source) {}
  Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f& ref_depth, int cur_index,
                               DepthSource& depth) override {
    ref_depth_[ref_index] = ref_depth.clone();
    return source_->RefFromCur(ref_index, ref_depth, cur_index, depth);
  }
  std::map<int, cv::Mat1f> ref_depth_;

 private:
  EgoMotionSource* source_;
};

TEST_F(TrackerTest, EgoMotionIsGivenTheEstimateOrTheModelAtTheReference) {
  Vector6d bias;
  bias << 0.15, 0.0, 0.0, 0.0, 0.0, 0.0;
  OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
  testing::MemoryDepthSource source = scene_->Source();
  for (const std::string reference_depth : {"estimate", "model"}) {
    RecordingEgoMotion recording(&biased);
    TrackerOptions options;
    options.ego_reference_depth = reference_depth;
    const TrackSummary summary = Track(source, &recording, *scene_->renderer, scene_->truth[0].world_from_cam, options);
    ASSERT_EQ(recording.ref_depth_.size(), 9u);  // references 0, 10, ..., 80
    for (const auto& [ref, depth] : recording.ref_depth_) {
      const cv::Mat1f expected = reference_depth == "model"
                                     ? scene_->renderer->RenderDepth(source.DepthCamera(), summary.frames[ref].world_from_cam)
                                     : scene_->depth[ref];
      EXPECT_EQ(cv::norm(depth, expected, cv::NORM_INF), 0) << reference_depth << " at reference " << ref;
    }
    // The biased track is off the truth, so the model there is not the true depth.
    if (reference_depth == "model") {
      EXPECT_GT(cv::norm(recording.ref_depth_[80], scene_->depth[80], cv::NORM_INF), 0);
    }
  }
}

// Another source's estimates, after asking for the current frame's depth as the ego-motion net does.
class DepthAskingEgoMotion : public EgoMotionSource {
 public:
  explicit DepthAskingEgoMotion(EgoMotionSource* source) : source_(source) {}
  Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f& ref_depth, int cur_index,
                               DepthSource& depth) override {
    depth.Depth(cur_index);
    return source_->RefFromCur(ref_index, ref_depth, cur_index, depth);
  }

 private:
  EgoMotionSource* source_;
};

TEST_F(TrackerTest, AFramesDepthIsComputedOnceAndOnlyWhereItIsNeeded) {
  Vector6d bias;
  bias << 0.15, 0.0, 0.0, 0.0, 0.2 * M_PI / 180, 0.0;
  OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
  testing::MemoryDepthSource memory = scene_->Source();
  std::map<int, int> asked;
  const auto track = [&](EgoMotionSource* ego) {
    testing::CountingDepthSource counting(memory);
    TrackerOptions options;
    options.m = 10;
    const TrackSummary summary = Track(counting, ego, *scene_->renderer, scene_->truth[0].world_from_cam, options);
    asked = counting.asked;
    return summary;
  };
  std::map<int, int> every_frame_once, references_once;
  for (int i = 0; i < 90; ++i) every_frame_once[i] = 1;
  for (int i = 0; i <= 80; i += 10) references_once[i] = 1;
  // An ego-motion that needs no depth but its reference's (flow): only registration's references are computed.
  const TrackSummary not_asking = track(&biased);
  EXPECT_EQ(asked, references_once);
  // One that asks for every frame's: each once, though a reference's is asked for twice. The track is the same.
  DepthAskingEgoMotion asking(&biased);
  const TrackSummary asking_summary = track(&asking);
  EXPECT_EQ(asked, every_frame_once);
  for (int i = 0; i < 90; ++i)
    ASSERT_TRUE(asking_summary.frames[i].world_from_cam.isApprox(not_asking.frames[i].world_from_cam, 0)) << i;
}

// A live feed in miniature: the frames listed (the others dropped), and what the tracker said it has passed.
class ListedFrames : public FrameSchedule {
 public:
  explicit ListedFrames(std::vector<int> frames) : frames_(std::move(frames)) {}
  std::optional<ScheduledFrame> Next(int last) override {
    const auto next = std::upper_bound(frames_.begin(), frames_.end(), last);
    if (next == frames_.end()) return std::nullopt;
    return ScheduledFrame{*next, std::chrono::steady_clock::now()};
  }
  void Passed(int frame) override { passed = std::max(passed, frame); }
  int passed = -1;

 private:
  std::vector<int> frames_;
};

// The depth of a frame the tracker has passed is not there any more (a live feed let it go).
class ReleasingDepthSource : public DepthSource {
 public:
  ReleasingDepthSource(DepthSource& source, const ListedFrames& schedule) : source_(source), schedule_(schedule) {}
  int Frames() const override { return source_.Frames(); }
  cv::Mat1f Depth(int index) override {
    if (index <= schedule_.passed) throw Error(Cat("frame ", index, " asked for after the tracker passed it"));
    return source_.Depth(index);
  }
  const Camera& DepthCamera() const override { return source_.DepthCamera(); }

 private:
  DepthSource& source_;
  const ListedFrames& schedule_;
};

TEST_F(TrackerTest, OnALiveFeedOnlyTheFramesTakenAreTrackedAndTheDroppedAreCounted) {
  std::vector<int> taken;
  for (int i = 0; i < 90; ++i)
    if (i % 7 != 3 && i % 7 != 4 && i != 10) taken.push_back(i);  // 10 would be a loop's end: it comes later
  OracleEgoMotion oracle(scene_->truth);
  for (const std::string mode : {"er", "r"}) {
    ListedFrames schedule(taken);
    testing::MemoryDepthSource memory = scene_->Source();
    ReleasingDepthSource depth(memory, schedule);
    TrackerOptions options;
    options.mode = mode;
    options.m = 10;
    std::vector<int> called;
    const TrackSummary summary =
        Track(depth, &oracle, *scene_->renderer, scene_->truth[0].world_from_cam, options, cv::Mat1b(),
              [&](int frame, const FrameResult&) {
                called.push_back(frame);
                return true;
              },
              nullptr, &schedule);
    ASSERT_EQ(summary.frames.size(), taken.size()) << mode;
    EXPECT_EQ(called, taken) << mode;
    EXPECT_EQ(summary.dropped_frames, 90 - static_cast<int>(taken.size())) << mode;
    EXPECT_NE(summary.BriefReport().find(Cat(summary.dropped_frames, " dropped")), std::string::npos);
    Trajectory truth, estimate;
    for (size_t k = 0; k < taken.size(); ++k) {
      EXPECT_EQ(summary.frames[k].frame, taken[k]);
      truth.push_back(scene_->truth[taken[k]]);
      estimate.push_back({scene_->truth[taken[k]].timestamp_s, summary.frames[k].world_from_cam});
    }
    EXPECT_LT(EvaluateTrajectory(truth, estimate).ate_mean_mm, 1.0) << mode;
    if (mode == "er") {  // a registration is applied m frames (in the feed's time) after its reference, or later
      int ref = 0;
      for (const FrameResult& f : summary.frames) {
        if (!f.registered) continue;
        EXPECT_GE(f.frame - ref, options.m) << f.frame;
        ref = f.frame;
      }
      EXPECT_GE(summary.registrations, 7);
    }
  }
}

TEST_F(TrackerTest, OfflineIsDeterministicOverlappedOrNotRealtimeGivesOnePosePerFrame) {
  Vector6d bias;
  bias << 0.1, 0.05, 0.0, 0.0, 0.0, 0.1 * M_PI / 180;
  OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
  Run("er", &biased);
  const TrackSummary first = last_;
  Run("er", &biased);
  for (size_t i = 0; i < first.frames.size(); ++i)
    ASSERT_TRUE(first.frames[i].world_from_cam.isApprox(last_.frames[i].world_from_cam, 0)) << "frame " << i;
  // The offline schedule's registration on a worker gives the very same poses as on the main thread.
  overlap_ = false;
  Run("er", &biased);
  EXPECT_GE(last_.registrations, 8);
  for (size_t i = 0; i < first.frames.size(); ++i)
    ASSERT_TRUE(first.frames[i].world_from_cam.isApprox(last_.frames[i].world_from_cam, 0)) << "frame " << i;
  overlap_ = true;
  const TrajectoryMetrics realtime = Run("er", &biased, "realtime");
  EXPECT_EQ(realtime.frames, int(scene_->truth.size()));
  EXPECT_GE(last_.registrations, 1);
  for (const FrameResult& frame : last_.frames) EXPECT_TRUE(IsValidPose(frame.world_from_cam));
}

// A registration whose optimum lies on the face of its search box is searched again around it; one still on the
// face is not used. Before, the optimum on the face was taken as it was (its NCC passed 0.6).
TEST_F(TrackerTest, AnOptimumOnTheSearchBoxIsSearchedAgainAndNotUsedWhenItStaysThere) {
  const auto first_frame_after = [&](double yaw_deg) {
    TrackerOptions options;
    options.mode = "r";
    options.recover = false;
    options.registration.max_translation_mm = 2;
    options.registration.max_rotation_deg = 5;
    Eigen::Isometry3d start = scene_->truth[0].world_from_cam;
    start.linear() = start.linear() * Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()).matrix();
    testing::MemoryDepthSource source({scene_->depth[0], scene_->depth[1]}, scene_->camera);
    const TrackSummary summary = Track(source, nullptr, *scene_->renderer, start, options);
    return std::pair{summary.frames[1], RotationAngle(summary.frames[1].world_from_cam.linear(),
                                                      scene_->truth[1].world_from_cam.linear()) * 180 / M_PI};
  };
  // 7 degrees off with a 5-degree box: the first search stops on its face, the second reaches the truth (measured:
  // 0.04 deg off; from 8 degrees it stops 2.3 deg off, in the trachea's valley of roll).
  const auto [reached, reached_deg] = first_frame_after(7);
  EXPECT_FALSE(reached.lost);
  EXPECT_LT(reached_deg, 1.0);
  // 16 degrees off: two boxes reach 10; the optimum stays on the face, and the frame keeps its guess, lost.
  const auto [stuck, stuck_deg] = first_frame_after(16);
  EXPECT_TRUE(stuck.lost);
  EXPECT_GT(stuck_deg, 14.0);
}

// Every mode runs under every schedule: --mode e with schedule realtime waited on a registration never started
// (std::future_error).
TEST_F(TrackerTest, EveryModeRunsUnderEverySchedule) {
  for (const char* schedule : {"offline", "realtime"})
    for (const char* mode : {"er", "e", "r"}) {
      OracleEgoMotion exact(scene_->truth);
      const TrajectoryMetrics metrics = Run(mode, &exact, schedule);
      EXPECT_EQ(metrics.frames, int(scene_->truth.size())) << mode << " " << schedule;
      EXPECT_LT(metrics.ate_mean_mm, 1.0) << mode << " " << schedule;  // true depth and exact ego-motion
      EXPECT_EQ(last_.registrations == 0, std::string(mode) == "e") << mode << " " << schedule;
    }
}

// A CT-derived mesh sits wherever the scanner put the patient: far from the origin and turned. Depth and relative
// poses are in camera frames, so tracking in that world must give the same track moved there.
TEST_F(TrackerTest, TheWorldFrameMovesTheTrackAndNothingElse) {
  // Ego-motion that drifts (as in EgoMotionDriftsAndRegistrationCorrectsIt), so that registration has work to do.
  Vector6d bias;
  bias << 0.15, 0.0, 0.0, 0.0, 0.2 * M_PI / 180, 0.0;
  const auto track_in = [&bias](const Eigen::Isometry3d& new_from_world) {
    TriangleMesh mesh = scene_->mesh;
    for (Eigen::Vector3f& vertex : mesh.vertices) vertex = (new_from_world * vertex.cast<double>()).cast<float>();
    const RaycastRenderer renderer(mesh);
    OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
    TrackerOptions options;
    options.m = 10;
    testing::MemoryDepthSource source = scene_->Source();
    TrackSummary summary = Track(source, &biased, renderer, new_from_world * scene_->truth[0].world_from_cam, options);
    for (FrameResult& frame : summary.frames) frame.world_from_cam = new_from_world.inverse() * frame.world_from_cam;
    return summary;  // moved back into the first world
  };
  const auto largest_difference_mm = [](const TrackSummary& a, const TrackSummary& b) {
    double largest = 0;
    for (size_t i = 0; i < a.frames.size(); ++i)
      largest = std::max(largest, testing::PositionError(a.frames[i].world_from_cam, b.frames[i].world_from_cam));
    return largest;
  };
  const auto ate_mm = [](const TrackSummary& summary) {
    return EvaluateTrajectory(scene_->truth, ToTrajectory(summary, scene_->truth)).ate_mean_mm;
  };
  Vector6d quarter_turns, ct_from_world;
  quarter_turns << 0, 0, 0, M_PI / 2, 0, M_PI / 2;
  ct_from_world << -152.5, -210.0, -812.0, 90 * M_PI / 180, 10 * M_PI / 180, 30 * M_PI / 180;
  // The axes permuted and flipped: exact in floats, so the same track to rounding. A tracker that searched or
  // recovered along world axes, or took the trachea to lie along one, would not give it.
  const TrackSummary in_world = track_in(Eigen::Isometry3d::Identity());
  const TrackSummary turned = track_in(PoseFromVector(quarter_turns));
  ASSERT_EQ(turned.frames.size(), in_world.frames.size());
  EXPECT_EQ(turned.registrations, in_world.registrations);
  EXPECT_LT(largest_difference_mm(turned, in_world), 1e-6);
  // Far from the origin the mesh's floats round otherwise, and registration, which stops anywhere in a valley of
  // NCC within its tolerance, may stop elsewhere (measured: up to 0.9 mm on one frame, and 2-4 deg of roll,
  // which a round airway does not show). The accuracy must be the same.
  const TrackSummary in_ct = track_in(PoseFromVector(ct_from_world));
  EXPECT_NEAR(ate_mm(in_ct), ate_mm(in_world), 0.1);
  EXPECT_LT(largest_difference_mm(in_ct, in_world), 1.5);
}

TEST_F(TrackerTest, LossIsMarkedAndRecovered) {
  // Frames 30-44 show something that is not the airway (a flat wall): registration cannot match them, the
  // tracker marks them lost and keeps the ego-motion estimate; once real depth returns it recovers.
  std::vector<cv::Mat1f> depth = scene_->depth;
  for (int i = 30; i < 45; ++i) depth[i] = cv::Mat1f(64, 64, 20.0f);
  for (int i = 30; i < 45; ++i)
    for (int v = 0; v < 64; ++v) depth[i](v, 0) = 5.0f + v;  // not constant, so NCC is defined
  testing::MemoryDepthSource source(depth, scene_->camera);
  OracleEgoMotion oracle(scene_->truth);
  TrackerOptions options;
  options.m = 10;
  const TrackSummary summary = Track(source, &oracle, *scene_->renderer, scene_->truth[0].world_from_cam, options);
  EXPECT_TRUE(summary.frames[40].lost);
  EXPECT_FALSE(summary.frames[89].lost);
  // Its confidence: near 1 on true depth before the loss and after the recovery, 0 while lost.
  EXPECT_GT(summary.frames[20].confidence, 0.9);
  EXPECT_EQ(summary.frames[40].confidence, 0);
  EXPECT_GT(summary.frames[89].confidence, 0.9);
  EXPECT_GE(summary.recoveries, 1);
  EXPECT_GT(summary.lost_frames, 0);
  // While lost, the oracle ego-motion carries the pose: still on track.
  EXPECT_LT(testing::PositionError(summary.frames[45].world_from_cam, scene_->truth[45].world_from_cam), 2.0);
}

TEST_F(TrackerTest, ModesNeedTheirSources) {
  TrackerOptions options;
  testing::MemoryDepthSource source = scene_->Source();
  EXPECT_ERROR_MENTIONS(Track(source, nullptr, *scene_->renderer, scene_->truth[0].world_from_cam, options), "ego-motion");
  options.mode = "x";
  EXPECT_ERROR_MENTIONS(options.Check("track.yaml"), "track.yaml", "mode");
}

// The shipped configs read cleanly, the paper's loop is the paper's (all of the axial step, depth compared), and
// the flow loop keeps most of the axial step to the flow and compares log depth.
// Ego-motion that is right except over frames [from, to), where each frame adds 1 mm sideways, 1 mm back and
// 2 deg of yaw to the truth: what flow that follows a glare, or a pose net shown another airway, gives.
class CorruptedEgoMotion : public EgoMotionSource {
 public:
  CorruptedEgoMotion(Trajectory truth, int from, int to) : truth_(std::move(truth)), from_(from), to_(to) {}
  Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f&, int cur_index, DepthSource&) override {
    Vector6d bias;
    bias << 1.0, 0.0, -1.0, 0.0, 2 * M_PI / 180, 0.0;
    Eigen::Isometry3d ref_from_cur = Eigen::Isometry3d::Identity();
    for (int i = ref_index + 1; i <= cur_index; ++i) {
      ref_from_cur = ref_from_cur * RelativePose(truth_[i - 1].world_from_cam, truth_[i].world_from_cam);
      if (i >= from_ && i < to_) ref_from_cur = ref_from_cur * PoseFromVector(bias);
    }
    return ref_from_cur;
  }

 private:
  Trajectory truth_;
  int from_, to_;
};

// Longer sequences from near the carina into a main bronchus and on, where the centreline matters.
class LumenTrackingTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new testing::TrackingCase(150);
    elsewhere_ = new testing::TrackingCase(40, 5);  // another airway
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete elsewhere_;
  }
  static testing::TrackingCase *scene_, *elsewhere_;
};
testing::TrackingCase* LumenTrackingTest::scene_ = nullptr;
testing::TrackingCase* LumenTrackingTest::elsewhere_ = nullptr;

TEST_F(LumenTrackingTest, EveryPoseStaysInsideTheLumen) {
  // Ego-motion alone, drifting 0.4 mm a frame sideways: without the centreline it leaves the airway.
  Vector6d bias;
  bias << 0.4, 0.0, 0.0, 0.0, 0.0, 0.0;
  TrackerOptions options;
  options.mode = "e";
  const auto run = [&](const AirwayTree* airway) {
    OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
    testing::MemoryDepthSource source = scene_->Source();
    return Track(source, &biased, *scene_->renderer, scene_->truth[0].world_from_cam, options, cv::Mat1b(), nullptr,
                 airway);
  };
  const auto deepest_outside_mm = [&](const TrackSummary& summary) {
    double outside = -1e9;
    for (const FrameResult& frame : summary.frames)
      outside = std::max(outside, scene_->tree.SignedDistance(frame.world_from_cam.translation()));
    return outside;
  };
  EXPECT_GT(deepest_outside_mm(run(nullptr)), 5.0);
  const TrackSummary kept = run(&scene_->tree);
  EXPECT_LE(deepest_outside_mm(kept), -options.lumen_margin_mm + 1e-9);
  EXPECT_GT(kept.kept_inside, 0);
  EXPECT_GT(kept.lost_frames, 0);  // leaving the lumen is a loss
}

TEST_F(LumenTrackingTest, ASearchDoesNotReplaceARegistrationThatHolds) {
  // Every registration searched (any correction counts as too large): along the straight trachea NCC is nearly flat
  // and a search finds poses about as good far along the axis; none may replace a registration that did not fail.
  TrackerOptions options;
  options.m = 10;
  Vector6d bias;  // a little drift, so that every registration corrects something
  bias << 0.05, 0.0, 0.0, 0.0, 0.0, 0.0;
  const auto run = [&](const AirwayTree* airway) {
    OracleEgoMotion biased(scene_->truth, PoseFromVector(bias));
    testing::MemoryDepthSource source = scene_->Source();
    return Track(source, &biased, *scene_->renderer, scene_->truth[0].world_from_cam, options, cv::Mat1b(), nullptr,
                 airway);
  };
  const TrackSummary plain = run(nullptr);
  options.lost_correction_mm = 1e-6;
  const TrackSummary searched = run(&scene_->tree);
  EXPECT_EQ(searched.searches, searched.registrations);
  for (size_t i = 0; i < plain.frames.size(); ++i) {
    ASSERT_FALSE(searched.frames[i].searched) << "frame " << i;
    ASSERT_LT(testing::PositionError(searched.frames[i].world_from_cam, plain.frames[i].world_from_cam), 1e-9)
        << "frame " << i;
  }
}

TEST_F(LumenTrackingTest, ACorruptedStretchIsFoundAgainAlongTheCentreline) {
  // Frames 40-69 are another airway's, and the ego-motion over them goes 30 mm and 60 deg astray: once the frames
  // are this airway's again, registration from the estimate cannot reach the scope; a search along the centreline
  // around the last good pose can.
  constexpr int kFrom = 40, kTo = 70;
  std::vector<cv::Mat1f> depth = scene_->depth;
  for (int i = kFrom; i < kTo; ++i) depth[i] = elsewhere_->depth[i - kFrom];
  TrackerOptions options;
  options.m = 10;
  const auto run = [&](const AirwayTree* airway) {
    CorruptedEgoMotion ego(scene_->truth, kFrom, kTo);
    testing::MemoryDepthSource source(depth, scene_->camera);
    return Track(source, &ego, *scene_->renderer, scene_->truth[0].world_from_cam, options, cv::Mat1b(), nullptr,
                 airway);
  };
  const TrackSummary found = run(&scene_->tree);
  SCOPED_TRACE(found.BriefReport());
  EXPECT_TRUE(found.frames[kTo - 1].lost);
  EXPECT_GE(found.searches, 1);
  EXPECT_GE(found.recoveries, 1);
  EXPECT_EQ(found.unrecovered_frames, 0);
  int back_on_track = -1;  // the first frame from which the error stays under 2 mm
  for (int i = int(found.frames.size()) - 1; i >= kTo; --i) {
    if (testing::PositionError(found.frames[i].world_from_cam, scene_->truth[i].world_from_cam) >= 2.0) break;
    back_on_track = i;
  }
  ASSERT_GE(back_on_track, kTo) << "never back on track";
  EXPECT_LE(back_on_track - kTo, 30) << "frames after the stretch before the track holds again";
  for (const FrameResult& frame : found.frames)
    ASSERT_LE(scene_->tree.SignedDistance(frame.world_from_cam.translation()), -options.lumen_margin_mm + 1e-9);
  // Without the centreline the wider box alone does not find it.
  const TrackSummary astray = run(nullptr);
  EXPECT_GT(testing::PositionError(astray.frames.back().world_from_cam, scene_->truth.back().world_from_cam), 5.0);
}

// Depth from another source, saying which frames face the wall.
class WallFacingDepthSource : public testing::MemoryDepthSource {
 public:
  WallFacingDepthSource(std::vector<cv::Mat1f> depth, Camera camera, int from, int to)
      : MemoryDepthSource(std::move(depth), camera), from_(from), to_(to) {}
  bool FacesWall(int index) override { return index >= from_ && index < to_; }

 private:
  int from_, to_;
};

// The scene's path tracked in er (m = 10, true relative poses) on `depth`, whose frames from-to face the wall.
TrackSummary TrackFacingTheWall(const testing::TrackingCase& scene, const std::vector<cv::Mat1f>& depth, int from,
                                int to, const std::string& wall_frames) {
  TrackerOptions options;
  options.m = 10;
  options.wall_frames = wall_frames;
  OracleEgoMotion ego(scene.truth);
  WallFacingDepthSource source(depth, scene.camera, from, to);
  return Track(source, &ego, *scene.renderer, scene.truth[0].world_from_cam, options, cv::Mat1b(), nullptr,
               &scene.tree);
}

TEST_F(LumenTrackingTest, AReferenceFacingTheWallIsNotRegistered) {
  // Frames 50-79 face the wall, and their depth, as a depth net's there, reads a lumen: the lumen 60 frames (about
  // 25 mm) deeper. Registered, they drag the estimate there; skipped, the loop is the ego-motion's alone.
  constexpr int kFrom = 50, kTo = 80, kAhead = 60;
  std::vector<cv::Mat1f> depth = scene_->depth;
  for (int i = kFrom; i < kTo; ++i) depth[i] = scene_->depth[i + kAhead];
  const auto run = [&](const std::string& wall_frames) {
    return TrackFacingTheWall(*scene_, depth, kFrom, kTo, wall_frames);
  };
  const auto worst_error_mm = [&](const TrackSummary& summary) {
    double worst = 0;
    for (size_t i = 0; i < summary.frames.size(); ++i)
      worst = std::max(worst,
                       testing::PositionError(summary.frames[i].world_from_cam, scene_->truth[i].world_from_cam));
    return worst;
  };
  const TrackSummary registered = run("register"), skipped = run("skip");
  SCOPED_TRACE(skipped.BriefReport());
  EXPECT_GT(worst_error_mm(registered), 5.0);
  EXPECT_LT(worst_error_mm(skipped), 0.5);
  EXPECT_EQ(skipped.wall_references, 3);  // the references at 50, 60 and 70
  EXPECT_EQ(skipped.registrations, registered.registrations - 3);
  EXPECT_EQ(skipped.lost_frames, 0);
  EXPECT_EQ(skipped.searches, 0);
  // The loops of those references end unregistered.
  for (int i = kFrom + 10; i <= kTo; i += 10) EXPECT_FALSE(skipped.frames[i].registered) << "frame " << i;
  EXPECT_NE(skipped.BriefReport().find("3 references facing the wall"), std::string::npos);
  // Registration alone: each of those frames keeps the pose before them.
  TrackerOptions options;
  options.mode = "r";
  options.wall_frames = "skip";
  WallFacingDepthSource source(depth, scene_->camera, kFrom, kTo);
  const TrackSummary alone = Track(source, nullptr, *scene_->renderer, scene_->truth[0].world_from_cam, options,
                                   cv::Mat1b(), nullptr, &scene_->tree);
  EXPECT_EQ(alone.wall_references, kTo - kFrom);
  for (int i = kFrom; i < kTo; ++i) {
    EXPECT_FALSE(alone.frames[i].registered) << "frame " << i;
    EXPECT_TRUE(alone.frames[i].world_from_cam.isApprox(alone.frames[kFrom - 1].world_from_cam)) << "frame " << i;
  }
}

TEST_F(LumenTrackingTest, AFailureFacingTheWallIsNoLossUnderNoLoss) {
  // Frames 40-69 face the wall and their depth matches nothing (noise, as a net reads what it cannot): registered
  // as any other, they are a loss and searched for; under no_loss they are registered and fail, and the ego-motion
  // carries on.
  constexpr int kFrom = 40, kTo = 70;
  std::vector<cv::Mat1f> depth = scene_->depth;
  cv::RNG rng(7);
  for (int i = kFrom; i < kTo; ++i) {
    depth[i] = cv::Mat1f(depth[i].size());
    rng.fill(depth[i], cv::RNG::UNIFORM, 5.0, 150.0);
  }
  const auto run = [&](const std::string& wall_frames) {
    return TrackFacingTheWall(*scene_, depth, kFrom, kTo, wall_frames);
  };
  const TrackSummary registered = run("register"), kept = run("no_loss");
  SCOPED_TRACE(kept.BriefReport());
  EXPECT_GT(registered.lost_frames, 0);
  EXPECT_GT(registered.searches, 0);
  EXPECT_EQ(kept.wall_references, 3);
  EXPECT_EQ(kept.registrations, registered.registrations);  // registered, unlike under skip
  EXPECT_EQ(kept.lost_frames, 0);
  EXPECT_EQ(kept.searches, 0);
  for (size_t i = 0; i < kept.frames.size(); ++i)
    ASSERT_LT(testing::PositionError(kept.frames[i].world_from_cam, scene_->truth[i].world_from_cam), 0.5)
        << "frame " << i;
}

TEST(ShippedTrackConfigs, ThePapersLoopIsThePapersAndTheFlowLoopIsItsOwn) {
  const std::string configs = std::string(DDVNB_SOURCE_DIR) + "/configs/";
  for (const std::string path : {"lite/track.yaml", "paper/track.yaml", "lite/track-flow.yaml"}) {
    const TrackerOptions options =
        ReadTrackerOptions(ConfigReader::FromFile(configs + path).Section("tracker"));
    const bool flow = path == "lite/track-flow.yaml";
    EXPECT_EQ(options.registration.compared, flow ? "log_depth" : "depth") << path;
    if (flow) {
      EXPECT_GT(options.axial_correction, 0) << path;
      EXPECT_LT(options.axial_correction, 0.5) << path;  // a share: the flow carries most of the axis
      EXPECT_GT(options.roll_correction, 0) << path;
      EXPECT_LT(options.roll_correction, 1) << path;
    } else {
      EXPECT_EQ(options.axial_correction, 1.0) << path;
      EXPECT_EQ(options.roll_correction, 1.0) << path;
    }
    EXPECT_EQ(options.wall_frames, flow ? "no_loss" : "register") << path;  // the paper registers every reference
    EXPECT_EQ(options.registration.threads, 2) << path;  // both cores, at most DDVNB_THREADS
  }
}

// The automatic start on a frame of the upper trachea, whose depth shows no roll: the first frame's rings (the
// default start_roll) turn the start to the roll the scope has, here the back at the image's right; without a
// frame to look at, the start is the depth's, as start_roll "depth" gives it.
TEST(StartAtTrachea, TheFirstFramesRingsGiveTheStartItsRoll) {
  const testing::TrackingCase scene(1);
  const Camera camera = scene.camera.Resized(128, 128);
  const Branch& trachea = scene.tree.branches[0];
  const Eigen::Vector3d z = trachea.AxisDirection(15), axis = PosteriorAxis(scene.tree);
  const Eigen::Vector3d back = (axis - axis.dot(z) * z).normalized();
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d y = z.cross(back);  // the image's down, the back to its right
  truth.linear() << y.cross(z), y, z;
  truth.translation() = trachea.AxisPoint(15);
  ASSERT_GT(truth.linear().col(0).dot(back), 0.999);
  const cv::Mat1f depth = scene.renderer->RenderDepth(camera, truth);
  const cv::Mat3b frame = ShadeFrame(scene.renderer->RenderSurface(camera, truth), camera, truth,
                                     DrawMaterial("patient", 5), RingedSegments(scene.tree), 1);
  TrackerOptions options;
  options.registration.threads = 1;
  const RegistrationSummary ringed =
      StartAtTrachea(scene.tree, depth, camera, cv::Mat1b(), *scene.renderer, options, 15.0, frame);
  const Eigen::Matrix3d error = truth.linear().transpose() * ringed.world_from_cam.linear();
  EXPECT_LT(SplitViewAndRoll(error).roll_rad * 180 / M_PI, 15) << ringed.BriefReport();
  EXPECT_LT((ringed.world_from_cam.translation() - truth.translation()).norm(), 3) << ringed.BriefReport();

  const RegistrationSummary unlooked =
      StartAtTrachea(scene.tree, depth, camera, cv::Mat1b(), *scene.renderer, options, 15.0, cv::Mat3b());
  options.search.start_roll = "depth";
  const RegistrationSummary by_depth =
      StartAtTrachea(scene.tree, depth, camera, cv::Mat1b(), *scene.renderer, options, 15.0, frame);
  EXPECT_TRUE(unlooked.world_from_cam.isApprox(by_depth.world_from_cam, 1e-12));
}

}  // namespace
}  // namespace ddvnb
