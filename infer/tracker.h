#pragma once
// The dual-loop tracker of DD-VNB (paper section III.B, Fig. 2). Modes: "er" (ours: ego-motion every frame,
// registration every m frames), "e" (ego-motion only, the same ref/m pairing), "r" (registration only, each frame
// from the previous result). In er, registration of z_ref starts at ref from the current estimate while the
// ego-motion loop outputs world_from_ref * ref_from_(ref+i); when it finishes, world_from_(ref+m) is the refined
// world_from_ref chained with ref_from_(ref+m), the next reference and initial guess. The output is causal.
// Schedules: "offline" (deterministic: a registration started at ref is applied at ref+m) and "realtime"
// (registration on a worker thread, applied at the first frame >= ref+m at which it has finished).
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "infer/centreline_search.h"
#include "infer/posterior_wall.h"
#include "infer/registration.h"
#include "infer/tracking_confidence.h"
#include "sim/airway_tree.h"

namespace ddvnb {

class ConfigReader;

// Depth of frame i (mm, 0 = none) at the network's resolution, from the depth net or the truth.
class DepthSource {
 public:
  virtual ~DepthSource() = default;
  virtual int Frames() const = 0;
  virtual cv::Mat1f Depth(int index) = 0;
  virtual const Camera& DepthCamera() const = 0;  // the camera of those depth maps
  // Frame i shows no lumen: the scope faces the wall (infer/wall_view.h), where an estimate's depth is not to be
  // registered. Only a source that sees frames can tell; the truth is right everywhere.
  virtual bool FacesWall(int /*index*/) { return false; }
};

// ref_from_cur between two frames (the ego-motion net, flow, or an oracle in tests). A source that needs the
// current frame's depth asks `depth` for it: that is a depth-net forward, which the tracker makes only for the frames
// that something asks for (flow asks only where it cannot follow the texture; registration's references are asked for
// by the tracker itself).
class EgoMotionSource {
 public:
  virtual ~EgoMotionSource() = default;
  virtual Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f& ref_depth, int cur_index,
                                       DepthSource& depth) = 0;
};

struct TrackerOptions {
  std::string mode = "er";           // er, e, r
  std::string schedule = "offline";  // offline, realtime
  // Offline: a loop's registration runs on a worker while ego-motion follows the loop's frames, and its result is
  // taken at ref + m as without it (the trajectory is the same, byte for byte). Realtime always overlaps.
  bool overlap = true;
  int m = 10;                        // frames per registration loop
  double lost_ncc = 0.6;             // a registration below this marks tracking as lost
  bool recover = true;               // on loss, search wider around the guess, then along the centreline
  double recovery_scale = 2.0;       // search box multiplier of the wider search
  // With the airway's centreline (the tracker's `airway`): every output pose is kept this far inside the lumen
  // (the scope's radius, less what the model may be off by) ...
  double lumen_margin_mm = 1.5;
  // ... an ego-motion pose further outside than this before it is kept in marks a loss, and so does a
  // registration that fails or moves the pose further than lost_correction_mm; a loss is searched for along the
  // centreline within search_radius_mm of the last good pose and of the guess (half that for a loss just seen).
  double lost_outside_mm = 3.0;
  double lost_correction_mm = 10.0;
  double search_radius_mm = 30.0;
  // A reference whose frame faces the wall (DepthSource::FacesWall): "register" (as any other, the paper), "skip"
  // (not registered: its loop is ego-motion's alone) or "no_loss" (registered, the result kept only where it holds
  // and moves the pose less than lost_correction_mm; a failure there is no loss and searches nothing). F+R takes
  // no_loss (docs/tuning.md: skip helped the patient style and hurt the phantoms', where the cue misfires).
  std::string wall_frames = "register";
  CentrelineSearchOptions search;
  double realtime_fps = 30;          // realtime: frames arrive at this rate (a live feed); 0 = as fast as possible
  // Share of a registration's step along the optical axis that is applied (1 = all, the paper). In a tube that
  // step is the one registration is least sure of, and on estimated depth it is biased (docs/tuning.md); an
  // ego-motion that measures it (flow) can carry it instead.
  double axial_correction = 1.0;
  // Where the registered match falls off sharply along the optical axis (AxialSharpness, `axial_probe_mm` either
  // side: a carina ahead, a bend), depth sees the axis after all: the share rises from axial_correction to 1 as that
  // fall reaches `axial_sharpness` (0 = off: always axial_correction).
  double axial_sharpness = 0.0;
  double axial_probe_mm = 2.0;
  // Share of a registration's turn about the optical axis (roll) that is applied (1 = all, the paper). Depth does
  // not see roll in a round tube, and on estimated depth registration's roll wanders there; flow measures it.
  double roll_correction = 1.0;
  // How fast ego-motion's scale along the optical axis is learnt from registration (0 = never: the axis as
  // measured). Flow follows 0.96-0.98 of the scope's advance (light and the wall's expansion travel with it), so
  // with little of registration's axial step taken the estimate lags behind an advance and runs deep on a
  // withdrawal (docs/tuning.md). After each registration that holds, the scale moves by this times its axial step
  // over the axial motion of the loop that led to it (the ratio within [-1, 1]; loops moving at least 1 mm along the
  // axis), and stays within [0.8, 1.25]: an integral term beside axial_correction's proportional one.
  double axial_gain_rate = 0.0;
  // The reference depth map ego-motion is given: "estimate" (the depth net's, the paper) or "model" (the airway
  // model rendered at the reference's estimated pose). The model has the scale the depth net gets wrong; an error
  // of the pose along a tube hardly changes what it renders.
  std::string ego_reference_depth = "estimate";
  ConfidenceOptions confidence;      // FrameResult::confidence
  RegistrationOptions registration;
  void Check(const std::string& context = "tracker") const;
};

TrackerOptions ReadTrackerOptions(const ConfigReader& section);

struct FrameResult {
  int frame = 0;            // the frame's index in the video (a live feed's tracked frames may skip some)
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  bool registered = false;  // a registration result was applied at this frame
  bool lost = false;
  bool searched = false;    // the pose applied here is a centreline search's
  double ncc = 0;           // of the registration applied here (0 if none)
  double guess_ncc = 0;     // the same registration's at its guess, where it started
  // The same registration's step from its guess, in the guess's camera frame: along the optical axis (+ forwards)
  // and across it, and the share of the axial step the tracker took (0: none, the registration lost or not
  // applied; axial_correction, more where the match shows the axis; 1: all of it).
  double step_axial_mm = 0, step_lateral_mm = 0, axial_share = 0;
  double axial_gain = 1;    // the scale of this frame's ego-motion along the optical axis (axial_gain_rate)
  double outside_mm = 0;    // how far the pose was moved back inside the lumen
  double confidence = 1;    // 0-1, how much the pose can be trusted (TrackingConfidence); 0 while lost
  double depth_ms = 0, ego_ms = 0, registration_ms = 0;
  // When the frame was there (its FrameSchedule's: a live feed's arrival; on a paced recording, realtime_fps > 0, its
  // time in the feed, however late the tracker turned to it; else when the tracker did) and when its pose was out:
  // the latency a live user sees.
  std::chrono::steady_clock::time_point arrived, reported;
};

struct TrackSummary {
  std::vector<FrameResult> frames;  // the frames tracked, in order (FrameResult::frame)
  int dropped_frames = 0;           // a live feed's frames the tracker had no time for (skipped between two tracked)
  int registrations = 0, lost_frames = 0, recoveries = 0;
  int searches = 0;                 // centreline searches run (whether or not their pose was taken)
  int kept_inside = 0;              // frames whose pose was moved back inside the lumen
  int wall_references = 0;          // references whose frames faced the wall (wall_frames skip or no_loss)
  std::vector<int> frames_to_recover;  // per recovery: frames from the loss to it
  int unrecovered_frames = 0;       // lost at the end, never recovered
  double seconds = 0;
  double Hz() const { return seconds > 0 ? frames.size() / seconds : 0; }
  std::string BriefReport() const;
};

// The frames the tracker turns to and when each was there.
struct ScheduledFrame {
  int index = 0;
  std::chrono::steady_clock::time_point arrived;
};
class FrameSchedule {
 public:
  virtual ~FrameSchedule() = default;
  // The frame to track after frame `last` (-1: the first), waiting until it is there; nullopt: no more. On a live
  // feed, the newest that has arrived: the frames between are dropped, so the tracker never falls further behind.
  virtual std::optional<ScheduledFrame> Next(int last) = 0;
  // Frames up to `frame` will not be asked for again (a live feed can let them go).
  virtual void Passed(int /*frame*/) {}
};

// Called with each frame's index and result as soon as its pose is out, in frame order (progress, streaming);
// returns whether to go on: false ends the track after this frame (Ctrl-C), its summary holding the frames done.
using TrackCallback = std::function<bool(int frame, const FrameResult& result)>;

// `mask` (optional) at the depth maps' resolution. Registration runs at options.registration.size. `airway`
// (optional): the model's centreline, for the lumen constraint and the centreline search. `schedule` (optional):
// which frames, and when; without one, every frame of `depth` in turn, under the realtime schedule at realtime_fps.
// `initial_world_from_cam` is the pose of the schedule's first frame.
TrackSummary Track(DepthSource& depth, EgoMotionSource* ego_motion, const DepthRenderer& renderer,
                   const Eigen::Isometry3d& initial_world_from_cam, const TrackerOptions& options,
                   const cv::Mat1b& mask = cv::Mat1b(), const TrackCallback& callback = nullptr,
                   const AirwayTree* airway = nullptr, FrameSchedule* schedule = nullptr);

// The mask resized (nearest) to the registration resolution, cropped like PrepareRegistrationDepth; empty stays
// empty.
cv::Mat1b RegistrationMask(const cv::Mat1b& mask, const Camera& camera, const RegistrationOptions& options);

// The first pose, from the trachea (InitializeAtTrachea with the tracker's registration and search), for a frame's
// depth at `depth_camera` and its scope mask (optional, the same size): both brought to registration's resolution
// first, as Track does. `frame`: the prepared frame at the depth's size, where search.start_roll "rings" looks for
// the back (empty: none to look at, the start's roll is the depth's); what it saw goes to `rings` (optional; left
// as it was where nothing was looked at).
RegistrationSummary StartAtTrachea(const AirwayTree& tree, const cv::Mat1f& depth_mm, const Camera& depth_camera,
                                   const cv::Mat1b& mask, const DepthRenderer& renderer, const TrackerOptions& options,
                                   std::optional<double> start_depth_mm, const cv::Mat3b& frame,
                                   PosteriorWall* rings = nullptr);

}  // namespace ddvnb
