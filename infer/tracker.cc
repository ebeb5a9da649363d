#include "infer/tracker.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <thread>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "core/config.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/se3.h"

namespace ddvnb {
namespace {

double Milliseconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// The tracker's view of the depth source: a frame's depth is computed when first asked for, once (the ego-motion
// source and the next reference may both ask for it), and the time it took is kept for that frame's report.
class OnDemandDepth : public DepthSource {
 public:
  explicit OnDemandDepth(DepthSource& source) : source_(source) {}
  int Frames() const override { return source_.Frames(); }
  const Camera& DepthCamera() const override { return source_.DepthCamera(); }
  bool FacesWall(int index) override { return source_.FacesWall(index); }
  cv::Mat1f Depth(int index) override {
    if (index != index_) {
      const auto t0 = std::chrono::steady_clock::now();
      depth_ = source_.Depth(index);
      index_ = index;
      milliseconds_ += Milliseconds(t0);
    }
    return depth_;
  }
  // The time spent computing depth since the last call.
  double TakeMilliseconds() { return std::exchange(milliseconds_, 0.0); }

 private:
  DepthSource& source_;
  int index_ = -1;
  cv::Mat1f depth_;
  double milliseconds_ = 0;
};

// One registration, with a wider retry from the same guess and a centreline search when it fails and recovery
// is on.
struct RegistrationOutcome {
  RegistrationSummary summary;
  bool searched = false;  // the pose is a centreline search's
  bool wall = false;      // of a reference facing the wall (wall_frames no_loss): neither retried nor searched
  double axial_sharpness = 0;  // of the registered pose (AxialSharpness), where the tracker weighs it
};

// Frames after a loss began in which the tracker's state is not trusted yet.
constexpr int kRecentLossFrames = 60;

// How much better than the registration's NCC a centreline search's must be to replace a registration that did not
// fail.
constexpr double kSearchNccMargin = 0.05;

// The range of ego-motion's axial scale (TrackerOptions::axial_gain_rate), and the least motion along the axis of a
// loop whose registration moves it: a loop that hardly moves shows no scale.
constexpr double kMinAxialGain = 0.8, kMaxAxialGain = 1.25;
constexpr double kMinGainAdvanceMm = 1.0;

// Stretches of one branch that overlap are searched once.
std::vector<AxisStretch> MergedStretches(std::vector<AxisStretch> stretches) {
  std::sort(stretches.begin(), stretches.end(), [](const AxisStretch& a, const AxisStretch& b) {
    return a.branch != b.branch ? a.branch < b.branch : a.from_mm < b.from_mm;
  });
  std::vector<AxisStretch> merged;
  for (const AxisStretch& s : stretches) {
    if (!merged.empty() && merged.back().branch == s.branch && s.from_mm <= merged.back().to_mm)
      merged.back().to_mm = std::max(merged.back().to_mm, s.to_mm);
    else
      merged.push_back(s);
  }
  return merged;
}

// Every frame of a recording in turn; under the realtime schedule at realtime_fps, frame i is not there before its
// time in the feed (however late the tracker turns to it: a recording is never dropped from).
class EveryFrame : public FrameSchedule {
 public:
  EveryFrame(int frames, double paced_fps) : frames_(frames), paced_fps_(paced_fps) {}
  std::optional<ScheduledFrame> Next(int last) override {
    const int index = last + 1;
    if (index >= frames_) return std::nullopt;
    if (paced_fps_ <= 0) return ScheduledFrame{index, std::chrono::steady_clock::now()};
    const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(index / paced_fps_));
    std::this_thread::sleep_until(due);
    return ScheduledFrame{index, due};
  }

 private:
  int frames_;
  double paced_fps_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

void TrackerOptions::Check(const std::string& context) const {
  CheckOption(mode == "er" || mode == "e" || mode == "r", context, "mode", "must be er, e or r", mode);
  CheckOption(schedule == "offline" || schedule == "realtime", context, "schedule", "must be offline or realtime",
              schedule);
  CheckOption(m >= 1, context, "m", "must be >= 1", m);
  CheckOption(recovery_scale >= 1, context, "recovery_scale", "must be >= 1", recovery_scale);
  CheckOption(realtime_fps >= 0, context, "realtime_fps", "must be >= 0", realtime_fps);
  CheckOption(ego_reference_depth == "estimate" || ego_reference_depth == "model", context, "ego_reference_depth",
              "must be estimate or model", ego_reference_depth);
  CheckOption(axial_correction >= 0 && axial_correction <= 1, context, "axial_correction", "must be in [0, 1]",
              axial_correction);
  CheckOption(std::isfinite(axial_sharpness) && axial_sharpness >= 0, context, "axial_sharpness", "must be >= 0",
              axial_sharpness);
  CheckOption(std::isfinite(axial_probe_mm) && axial_probe_mm > 0, context, "axial_probe_mm", "must be > 0",
              axial_probe_mm);
  CheckOption(roll_correction >= 0 && roll_correction <= 1, context, "roll_correction", "must be in [0, 1]",
              roll_correction);
  CheckOption(std::isfinite(axial_gain_rate) && axial_gain_rate >= 0 && axial_gain_rate <= 1, context,
              "axial_gain_rate", "must be in [0, 1]", axial_gain_rate);
  CheckOption(std::isfinite(lumen_margin_mm) && lumen_margin_mm >= 0, context, "lumen_margin_mm", "must be >= 0",
              lumen_margin_mm);
  CheckOption(std::isfinite(lost_outside_mm) && lost_outside_mm >= 0, context, "lost_outside_mm", "must be >= 0",
              lost_outside_mm);
  CheckOption(lost_correction_mm > 0, context, "lost_correction_mm", "must be > 0", lost_correction_mm);
  CheckOption(std::isfinite(search_radius_mm) && search_radius_mm > 0, context, "search_radius_mm", "must be > 0",
              search_radius_mm);
  CheckOption(wall_frames == "register" || wall_frames == "skip" || wall_frames == "no_loss", context, "wall_frames",
              "must be register, skip or no_loss", wall_frames);
  search.Check(context + ": search");
  confidence.Check(Cat(context, ": confidence"));
  registration.Check(context);
}

TrackerOptions ReadTrackerOptions(const ConfigReader& s) {
  TrackerOptions o;
  o.mode = s.Get<std::string>("mode", o.mode);
  o.schedule = s.Get<std::string>("schedule", o.schedule);
  o.overlap = s.Get<bool>("overlap", o.overlap);
  o.m = s.Get<int>("m", o.m);
  o.lost_ncc = s.Get<double>("lost_ncc", o.lost_ncc);
  o.recover = s.Get<bool>("recover", o.recover);
  o.recovery_scale = s.Get<double>("recovery_scale", o.recovery_scale);
  o.realtime_fps = s.Get<double>("realtime_fps", o.realtime_fps);
  o.axial_correction = s.Get<double>("axial_correction", o.axial_correction);
  o.axial_sharpness = s.Get<double>("axial_sharpness", o.axial_sharpness);
  o.axial_probe_mm = s.Get<double>("axial_probe_mm", o.axial_probe_mm);
  o.roll_correction = s.Get<double>("roll_correction", o.roll_correction);
  o.axial_gain_rate = s.Get<double>("axial_gain_rate", o.axial_gain_rate);
  o.ego_reference_depth = s.Get<std::string>("ego_reference_depth", o.ego_reference_depth);
  o.lumen_margin_mm = s.Get<double>("lumen_margin_mm", o.lumen_margin_mm);
  o.lost_outside_mm = s.Get<double>("lost_outside_mm", o.lost_outside_mm);
  o.lost_correction_mm = s.Get<double>("lost_correction_mm", o.lost_correction_mm);
  o.search_radius_mm = s.Get<double>("search_radius_mm", o.search_radius_mm);
  o.wall_frames = s.Get<std::string>("wall_frames", o.wall_frames);
  if (s.Has("search")) {
    const ConfigReader search = s.Section("search");
    o.search.step_mm = search.Get<double>("step_mm", o.search.step_mm);
    o.search.rolls = search.Get<int>("rolls", o.search.rolls);
    o.search.refine = search.Get<int>("refine", o.search.refine);
    o.search.hops = search.Get<int>("hops", o.search.hops);
    o.search.absolute = search.Get<bool>("absolute", o.search.absolute);
    o.search.prior_margin = search.Get<double>("prior_margin", o.search.prior_margin);
    o.search.position_margin = search.Get<double>("position_margin", o.search.position_margin);
    o.search.start_roll = search.Get<std::string>("start_roll", o.search.start_roll);
    o.search.start_roll_margin = search.Get<double>("start_roll_margin", o.search.start_roll_margin);
  }
  if (s.Has("confidence")) o.confidence = ReadConfidenceOptions(s.Section("confidence"));
  if (s.Has("registration")) o.registration = ReadRegistrationOptions(s.Section("registration"));
  o.Check(s.source());
  return o;
}

std::string TrackSummary::BriefReport() const {
  const int slowest = frames_to_recover.empty() ? 0 : *std::max_element(frames_to_recover.begin(), frames_to_recover.end());
  return Cat("tracker: ", frames.size(), " frames in ", seconds, " s (", Hz(), " Hz)",
             dropped_frames ? Cat(", ", dropped_frames, " dropped (no time for them)") : "", ", ", registrations,
             " registrations, ", lost_frames, " frames lost, ", recoveries, " recoveries",
             recoveries ? Cat(" (within ", slowest, " frames)") : "",
             unrecovered_frames ? Cat(", lost for the last ", unrecovered_frames, " frames") : "", ", ", searches,
             " centreline searches, ", kept_inside, " poses kept inside the lumen",
             wall_references ? Cat(", ", wall_references, " references facing the wall") : "");
}

cv::Mat1b RegistrationMask(const cv::Mat1b& mask, const Camera& camera, const RegistrationOptions& options) {
  if (mask.empty()) return mask;
  if (mask.cols != camera.width || mask.rows != camera.height)
    throw Error(Cat("mask: ", mask.cols, "x", mask.rows, " but the frames' camera is ", camera.width, "x", camera.height));
  return CenterSquareResize(mask, options.size, cv::INTER_NEAREST);
}

RegistrationSummary StartAtTrachea(const AirwayTree& tree, const cv::Mat1f& depth_mm, const Camera& depth_camera,
                                   const cv::Mat1b& mask, const DepthRenderer& renderer, const TrackerOptions& options,
                                   std::optional<double> start_depth_mm, const cv::Mat3b& frame,
                                   PosteriorWall* rings) {
  Camera registration_camera;
  const cv::Mat1f depth = PrepareRegistrationDepth(depth_mm, depth_camera, options.registration, &registration_camera);
  // The registration's crop and resampling are square and centred: a direction in the frame is the same there.
  std::optional<Eigen::Vector2d> back_in_image;
  if (options.search.start_roll == "rings" && !frame.empty()) {
    const PosteriorWall wall = FindPosteriorWall(frame, mask);
    if (wall.found) back_in_image = wall.back_in_image;
    if (rings) *rings = wall;
  }
  return InitializeAtTrachea(tree, depth, registration_camera, renderer, options.registration, options.search,
                             RegistrationMask(mask, depth_camera, options.registration), start_depth_mm,
                             back_in_image);
}

namespace {

// One run of Track: the state its loops share (the loss, the evidence of the confidence, the summary so far) and
// the steps they are made of. RegisterOnce also runs on the registration's worker thread: it reads what the run
// was given and counts its searches atomically, nothing else.
class TrackRun {
 public:
  TrackRun(DepthSource& depth_source, EgoMotionSource* ego_motion, const DepthRenderer& renderer,
           const Eigen::Isometry3d& initial_world_from_cam, const TrackerOptions& options,
           const cv::Mat1b& depth_mask, const TrackCallback& callback, const AirwayTree* airway,
           FrameSchedule* schedule);
  TrackSummary Run();

 private:
  cv::Mat1f ForRegistration(const cv::Mat1f& depth_mm) const {
    return PrepareRegistrationDepth(depth_mm, depth_.DepthCamera(), options_.registration, nullptr);
  }
  RegistrationSummary RegisterInBox(const cv::Mat1f& estimate, const Eigen::Isometry3d& guess,
                                    const RegistrationOptions& box) const;
  // A registration that moves the pose this far from its guess is not trusted as it is.
  bool MovedTooFar(const RegistrationSummary& r, const Eigen::Isometry3d& guess) const {
    return (r.world_from_cam.translation() - guess.translation()).norm() > options_.lost_correction_mm;
  }
  bool WallReference(int i);
  RegistrationOutcome RegisterOnce(const cv::Mat1f& estimate, const Eigen::Isometry3d& guess,
                                   const Eigen::Isometry3d& last_good, bool suspect, bool was_lost, bool wall) const;
  Eigen::Isometry3d KeepInside(Eigen::Isometry3d pose, FrameResult& frame);
  bool RecentlyLost(int frame) const {
    return lost_ || (lost_since_ >= 0 && frame - lost_since_ <= kRecentLossFrames);
  }
  void MarkLost(int frame) {
    if (!lost_) lost_since_ = frame;
    lost_ = true;
  }
  Eigen::Isometry3d Accept(const RegistrationOutcome& outcome, const Eigen::Isometry3d& guess, bool ego_carries,
                           FrameResult& frame);
  void LearnAxialGain(double step_axial_mm);
  void CheckOutside(const FrameResult& frame, int i);
  FrameResult* NextFrame();
  void Report(FrameResult& frame);
  void TrackRegistrationOnly();
  void TrackDualLoop(int first_index, cv::Mat1f ref_depth);

  const TrackerOptions& options_;
  OnDemandDepth depth_;
  EgoMotionSource* ego_motion_;
  const DepthRenderer& renderer_;
  const Eigen::Isometry3d initial_world_from_cam_;
  const TrackCallback& callback_;
  const AirwayTree* airway_;
  const Camera camera_;   // of the registration's depth maps
  const cv::Mat1b mask_;  // at the registration's size
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  EveryFrame every_frame_;
  FrameSchedule* schedule_;
  std::optional<ScheduledFrame> first_;

  TrackSummary summary_;
  mutable std::atomic<int> searches_run_{0};  // counted by RegisterOnce, on the registration's worker thread too
  bool lost_ = false;
  int lost_since_ = -1;  // the frame at which the current loss began
  Eigen::Isometry3d last_good_;
  // Ego-motion left the lumen since the last registration: the next one searches the centreline.
  bool suspect_ = false;
  // What a frame's confidence rests on: the last registration's match, and when the last pose left the lumen.
  ConfidenceEvidence evidence_;
  int last_registration_frame_ = 0, last_outside_frame_ = -1;
  bool go_on_ = true;  // the callback has not asked to stop
  // Ego-motion's scale along the optical axis, and the advance along it of the loop that ended at the reference
  // being registered (its ego-motion, scaled).
  double axial_gain_ = 1;
  double reference_loop_advance_mm_ = 0;
};

TrackRun::TrackRun(DepthSource& depth_source, EgoMotionSource* ego_motion, const DepthRenderer& renderer,
                   const Eigen::Isometry3d& initial_world_from_cam, const TrackerOptions& options,
                   const cv::Mat1b& depth_mask, const TrackCallback& callback, const AirwayTree* airway,
                   FrameSchedule* schedule)
    : options_(options),
      depth_(depth_source),
      ego_motion_(ego_motion),
      renderer_(renderer),
      initial_world_from_cam_(initial_world_from_cam),
      callback_(callback),
      airway_(airway),
      camera_(depth_.DepthCamera().CenterSquare(options.registration.size)),
      mask_(RegistrationMask(depth_mask, depth_.DepthCamera(), options.registration)),
      every_frame_(depth_.Frames(), options.schedule == "realtime" && options.mode != "r" ? options.realtime_fps : 0.0),
      schedule_(schedule ? schedule : &every_frame_),
      last_good_(initial_world_from_cam) {
  if (options.mode != "r" && !ego_motion) throw Error(Cat("tracker: mode ", options.mode, " needs an ego-motion source"));
  first_ = schedule_->Next(-1);
  if (!first_) throw Error("tracker: no frames");
  last_registration_frame_ = first_->index;
}

// An optimum on the face of the search box may lie beyond it: the search is re-centred there once; an optimum
// still on its face is not used (the tracker treats it as lost).
RegistrationSummary TrackRun::RegisterInBox(const cv::Mat1f& estimate, const Eigen::Isometry3d& guess,
                                            const RegistrationOptions& box) const {
  RegistrationSummary found = Register(estimate, camera_, guess, renderer_, box, mask_);
  if (!found.at_bound) return found;
  RegistrationSummary again = Register(estimate, camera_, found.world_from_cam, renderer_, box, mask_);
  again.evaluations += found.evaluations;
  again.seconds += found.seconds;
  return again;
}

// Whether frame i's reference faces the wall where wall_frames treats such references apart (counted).
bool TrackRun::WallReference(int i) {
  const bool wall = options_.wall_frames != "register" && depth_.FacesWall(i);
  summary_.wall_references += wall;
  return wall;
}

// `suspect`: ego-motion left the lumen since the last registration, which a good NCC here need not contradict.
// `was_lost`: the tracker was lost within the last kRecentLossFrames frames (a recovery then may have been to the
// wrong place); any other loss is just seen, and searched for within half of search_radius_mm: a scope tracked a
// moment ago is near its estimate.
RegistrationOutcome TrackRun::RegisterOnce(const cv::Mat1f& estimate, const Eigen::Isometry3d& guess,
                                           const Eigen::Isometry3d& last_good, bool suspect, bool was_lost,
                                           bool wall) const {
  const auto started = std::chrono::steady_clock::now();
  RegistrationOutcome outcome;
  outcome.summary = RegisterInBox(estimate, guess, options_.registration);
  outcome.wall = wall;
  if (wall) return outcome;
  const auto failed = [&](const RegistrationSummary& r) { return r.ncc < options_.lost_ncc || r.at_bound; };
  if (failed(outcome.summary) && options_.recover) {
    RegistrationOptions wide = options_.registration;
    wide.max_translation_mm *= options_.recovery_scale;
    wide.max_rotation_deg = std::min(180.0, wide.max_rotation_deg * options_.recovery_scale);
    wide.max_evaluations *= 2;
    const RegistrationSummary retry = RegisterInBox(estimate, guess, wide);
    if (!retry.at_bound && (retry.ncc > outcome.summary.ncc || outcome.summary.at_bound)) outcome.summary = retry;
  }
  const bool jumped = MovedTooFar(outcome.summary, guess);
  if (options_.recover && airway_ && (failed(outcome.summary) || jumped || suspect)) {
    // The scope may be anywhere near where it was last seen or where ego-motion has taken the estimate since.
    const double radius_mm = was_lost ? options_.search_radius_mm : 0.5 * options_.search_radius_mm;
    std::vector<AxisStretch> stretches = StretchesNear(*airway_, last_good.translation(), radius_mm);
    for (const AxisStretch& s : StretchesNear(*airway_, guess.translation(), radius_mm)) stretches.push_back(s);
    stretches = MergedStretches(std::move(stretches));
    if (!stretches.empty()) {
      const RegistrationSummary found = SearchCentreline(*airway_, stretches, estimate, camera_, renderer_,
                                                         options_.registration, options_.search, mask_, guess);
      ++searches_run_;
      // Along a straight tube NCC is nearly flat, so a search finds poses as good as the registration's far along
      // the axis (measured: 32 mm along a trachea at NCC 0.992 against 0.989, and 34 mm at 0.963 where the
      // registration had stopped on its box). It replaces a registration whose match holds (NCC above lost_ncc,
      // on the box or not) only when clearly better.
      const bool match_lost = outcome.summary.ncc < options_.lost_ncc;
      const bool taken = !found.at_bound && (match_lost || suspect ||
                                             found.ncc > outcome.summary.ncc + kSearchNccMargin);
      if (taken) {
        const int evaluations = outcome.summary.evaluations + found.evaluations;
        outcome.summary = found;
        outcome.summary.evaluations = evaluations;
        outcome.searched = true;
      }
    }
  }
  if (options_.axial_sharpness > 0 && !outcome.searched && !failed(outcome.summary))
    outcome.axial_sharpness = AxialSharpness(estimate, camera_, outcome.summary.world_from_cam, renderer_,
                                             options_.registration, options_.axial_probe_mm, mask_);
  outcome.summary.seconds = Milliseconds(started) / 1e3;  // all of it: the retry and the search too
  return outcome;
}

// Every output pose inside the lumen: a pose outside is moved to the nearest point that is not.
Eigen::Isometry3d TrackRun::KeepInside(Eigen::Isometry3d pose, FrameResult& frame) {
  if (!airway_) return pose;
  const Eigen::Vector3d inside = airway_->KeepInside(pose.translation(), options_.lumen_margin_mm);
  frame.outside_mm = (inside - pose.translation()).norm();
  if (frame.outside_mm > 0) {
    ++summary_.kept_inside;
    last_outside_frame_ = frame.frame;
  }
  pose.translation() = inside;
  return pose;
}

// Applies a registration outcome at `frame` and records it there: a lost registration keeps the guess (ego-motion
// carries on). With ego-motion carrying them, only shares of registration's step along the optical axis and turn
// about it are taken.
Eigen::Isometry3d TrackRun::Accept(const RegistrationOutcome& outcome, const Eigen::Isometry3d& guess,
                                   bool ego_carries, FrameResult& frame) {
  ++summary_.registrations;
  frame.registered = true;
  frame.searched = outcome.searched;
  frame.ncc = evidence_.ncc = outcome.summary.ncc;
  frame.guess_ncc = evidence_.guess_ncc = outcome.summary.initial_ncc;
  Eigen::Isometry3d guess_from_registered = guess.inverse() * outcome.summary.world_from_cam;
  frame.step_axial_mm = guess_from_registered.translation().z();
  frame.step_lateral_mm = guess_from_registered.translation().head<2>().norm();
  frame.axial_share = 0;
  last_registration_frame_ = frame.frame;
  const bool good = outcome.summary.ncc >= options_.lost_ncc && !outcome.summary.at_bound;
  if (outcome.wall && (!good || MovedTooFar(outcome.summary, guess))) return guess;  // a frame facing the wall: its failure is no loss
  if (!good) {
    MarkLost(frame.frame);
    return guess;
  }
  if (lost_) {
    ++summary_.recoveries;
    summary_.frames_to_recover.push_back(frame.frame - lost_since_);
  }
  lost_ = false;
  frame.axial_share = 1;
  if (ego_carries && !outcome.searched) LearnAxialGain(frame.step_axial_mm);
  // A centreline search found the pose anew: none of the guess is kept.
  if (!ego_carries || outcome.searched || (options_.axial_correction == 1 && options_.roll_correction == 1))
    return outcome.summary.world_from_cam;
  // Of the axis, what the match's fall-off along it shows (0 where axial_sharpness is off, 1 at a sharp optimum).
  const double axis_seen =
      options_.axial_sharpness > 0 ? std::clamp(outcome.axial_sharpness / options_.axial_sharpness, 0.0, 1.0) : 0.0;
  frame.axial_share = options_.axial_correction + (1 - options_.axial_correction) * axis_seen;
  guess_from_registered.translation().z() *= frame.axial_share;
  guess_from_registered.linear() = ScaleRoll(guess_from_registered.linear(), options_.roll_correction);
  Eigen::Isometry3d refined = guess * guess_from_registered;
  // The step is taken out of the registered pose and put back: rounding that would compound loop after loop.
  refined.linear() = Eigen::Quaterniond(refined.linear()).normalized().toRotationMatrix();
  return refined;
}

// A registration that holds finds the reference ahead of ego-motion's estimate where the loop before advanced
// further than ego-motion measured, and behind it where it withdrew further: the axial scale rises, and falls the
// other way.
void TrackRun::LearnAxialGain(double step_axial_mm) {
  if (options_.axial_gain_rate == 0 || std::abs(reference_loop_advance_mm_) < kMinGainAdvanceMm) return;
  const double ratio = std::clamp(step_axial_mm / reference_loop_advance_mm_, -1.0, 1.0);
  axial_gain_ = std::clamp(axial_gain_ + options_.axial_gain_rate * ratio, kMinAxialGain, kMaxAxialGain);
}

// Ego-motion that leaves the lumen is a loss, and makes the next registration search the centreline.
void TrackRun::CheckOutside(const FrameResult& frame, int i) {
  if (frame.outside_mm <= options_.lost_outside_mm) return;
  MarkLost(i);
  suspect_ = true;
}

// The next frame's result, or none: the schedule has no more, or the callback asked to stop.
FrameResult* TrackRun::NextFrame() {
  if (!go_on_) return nullptr;
  const int last = summary_.frames.empty() ? -1 : summary_.frames.back().frame;
  const std::optional<ScheduledFrame> next = summary_.frames.empty() ? first_ : schedule_->Next(last);
  if (!next) return nullptr;
  if (next->index <= last) throw Error(Cat("tracker: frame ", next->index, " scheduled after frame ", last));
  summary_.dropped_frames += next->index - last - 1;
  FrameResult& frame = summary_.frames.emplace_back();
  frame.frame = next->index;
  frame.arrived = next->arrived;
  return &frame;
}

void TrackRun::Report(FrameResult& frame) {
  frame.lost = lost_;
  if (lost_) ++summary_.lost_frames;
  evidence_.lost = lost_;
  evidence_.frames_since_registration = frame.frame - last_registration_frame_;
  evidence_.frames_since_outside = last_outside_frame_ < 0 ? -1 : frame.frame - last_outside_frame_;
  frame.confidence = TrackingConfidence(evidence_, options_.confidence);
  if (frame.registered && !lost_) last_good_ = frame.world_from_cam;
  frame.reported = std::chrono::steady_clock::now();
  if (callback_ && !callback_(frame.frame, frame)) go_on_ = false;
}

TrackSummary TrackRun::Run() {
  FrameResult* frame = NextFrame();
  const int first_index = frame->frame;
  cv::Mat1f ref_depth = depth_.Depth(first_index);
  frame->depth_ms = depth_.TakeMilliseconds();
  frame->world_from_cam = initial_world_from_cam_;
  Report(*frame);
  if (options_.mode == "r")
    TrackRegistrationOnly();
  else
    TrackDualLoop(first_index, ref_depth);
  if (lost_) summary_.unrecovered_frames = summary_.frames.back().frame + 1 - lost_since_;
  summary_.searches = searches_run_;
  summary_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return std::move(summary_);
}

// Mode r: each frame registered from the previous result.
void TrackRun::TrackRegistrationOnly() {
  Eigen::Isometry3d previous = initial_world_from_cam_;
  while (FrameResult* frame_ptr = NextFrame()) {
    FrameResult& frame = *frame_ptr;
    const int i = frame.frame;
    const cv::Mat1f current = depth_.Depth(i);
    frame.depth_ms = depth_.TakeMilliseconds();
    const bool wall = WallReference(i);
    if (wall && options_.wall_frames == "skip") {
      frame.world_from_cam = previous;
      Report(frame);
      schedule_->Passed(i);
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const RegistrationOutcome outcome =
        RegisterOnce(ForRegistration(current), previous, last_good_, false, RecentlyLost(i), wall);
    frame.registration_ms = Milliseconds(t0);
    previous = KeepInside(Accept(outcome, previous, false, frame), frame);  // no ego-motion to carry a share
    frame.world_from_cam = previous;
    Report(frame);
    schedule_->Passed(i);
  }
}

// Modes er and e: ego-motion every frame from the reference; in er the reference's registration is applied m frames
// on (offline: at ref + m; realtime: at the first frame after it has finished).
void TrackRun::TrackDualLoop(int first_index, cv::Mat1f ref_depth) {
  int ref = first_index;
  Eigen::Isometry3d world_from_ref = initial_world_from_cam_;
  const bool registering = options_.mode == "er";
  const bool realtime = options_.schedule == "realtime";
  const bool overlapped = realtime || options_.overlap;
  std::future<RegistrationOutcome> pending;
  RegistrationOutcome offline_outcome;
  bool wall_loop = false, skipped_loop = false;  // this loop's reference faced the wall; and is not registered
  const auto start_registration = [&](const cv::Mat1f& reference, const Eigen::Isometry3d& guess, int frame) {
    wall_loop = registering && WallReference(frame);
    skipped_loop = wall_loop && options_.wall_frames == "skip";
    if (!registering || skipped_loop) return;
    const bool searching = !wall_loop && std::exchange(suspect_, false);  // a wall's registration searches nothing
    const bool was_lost = RecentlyLost(frame);
    if (overlapped) {
      pending = std::async(std::launch::async, [this, reference, guess, good = last_good_, searching, was_lost,
                                                wall = wall_loop] {
        return RegisterOnce(reference, guess, good, searching, was_lost, wall);
      });
    } else {
      offline_outcome = RegisterOnce(reference, guess, last_good_, searching, was_lost, wall_loop);
    }
  };
  const auto registration_done = [&] {
    return !registering || skipped_loop || !realtime ||
           pending.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  };
  const auto ego_reference = [&](const cv::Mat1f& estimate) {
    return options_.ego_reference_depth == "model" ? renderer_.RenderDepth(depth_.DepthCamera(), world_from_ref)
                                                   : estimate;
  };
  cv::Mat1f ego_ref_depth = ego_reference(ref_depth);
  auto registration_started = std::chrono::steady_clock::now();
  start_registration(ForRegistration(ref_depth), world_from_ref, first_index);
  while (FrameResult* frame_ptr = NextFrame()) {
    FrameResult& frame = *frame_ptr;
    const int i = frame.frame;
    const auto t0 = std::chrono::steady_clock::now();
    Eigen::Isometry3d ref_from_cur = ego_motion_->RefFromCur(ref, ego_ref_depth, i, depth_);
    ref_from_cur.translation().z() *= axial_gain_;
    frame.axial_gain = axial_gain_;
    frame.depth_ms = depth_.TakeMilliseconds();  // when the ego-motion asked for frame i's depth
    frame.ego_ms = Milliseconds(t0) - frame.depth_ms;
    frame.world_from_cam = KeepInside(world_from_ref * ref_from_cur, frame);
    CheckOutside(frame, i);
    if (i - ref >= options_.m && registration_done()) {
      if (registering && !skipped_loop) {
        const RegistrationOutcome outcome = overlapped ? pending.get() : offline_outcome;
        frame.registration_ms = realtime ? Milliseconds(registration_started) : outcome.summary.seconds * 1e3;
        const Eigen::Isometry3d refined_world_from_ref = Accept(outcome, world_from_ref, true, frame);
        frame.world_from_cam = KeepInside(refined_world_from_ref * ref_from_cur, frame);
      }
      ref = i;
      reference_loop_advance_mm_ = ref_from_cur.translation().z();
      ref_depth = depth_.Depth(i);
      frame.depth_ms += depth_.TakeMilliseconds();
      world_from_ref = frame.world_from_cam;
      ego_ref_depth = ego_reference(ref_depth);
      registration_started = std::chrono::steady_clock::now();
      start_registration(ForRegistration(ref_depth), world_from_ref, i);
    }
    Report(frame);
    schedule_->Passed(ref - 1);  // the reference's frame is the flow's next start
  }
  if (pending.valid()) pending.wait();
}

}  // namespace

TrackSummary Track(DepthSource& depth_source, EgoMotionSource* ego_motion, const DepthRenderer& renderer,
                   const Eigen::Isometry3d& initial_world_from_cam, const TrackerOptions& options,
                   const cv::Mat1b& depth_mask, const TrackCallback& callback, const AirwayTree* airway,
                   FrameSchedule* schedule) {
  options.Check();
  return TrackRun(depth_source, ego_motion, renderer, initial_world_from_cam, options, depth_mask, callback, airway,
                  schedule)
      .Run();
}

}  // namespace ddvnb
