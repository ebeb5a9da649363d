#pragma once
// `ddvnb-infer track` as a library call: loads the airway, camera, frames (or true depth), nets and config, finds
// or reads the first pose, runs the dual-loop tracker and writes the TUM trajectory and, beside it, a per-frame
// CSV (with the centreline: where the scope is, and the way to a target), a trajectory plot, a mosaic (frame |
// estimated depth | depth rendered at the estimate), the trajectories as Slicer Markups curves and the effective config;
// with --igtl each pose goes out to a navigation system as soon as it is computed.
#include <optional>
#include <string>
#include <vector>

#include "infer/tracker.h"

namespace ddvnb {

// The frame rate of a frames folder with no timestamps and none given (a video has its own).
constexpr double kDefaultFps = 30;
// How far below the trachea's entry a video without a first pose begins unless told (a scope entering the trachea;
// the simulator's paths start there too).
constexpr double kDefaultStartDepthMm = 15;

struct TrackRequest {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string models_dir;                // depth.yaml, g_depth.pt, pose.yaml, pose_net.pt
  std::string airway, camera, frames, init_pose, out;
  // Without init_pose: how far below the trachea's entry the first frame is expected (InitializeAtTrachea); none:
  // anywhere in the trachea alike.
  std::optional<double> start_depth_mm = kDefaultStartDepthMm;
  std::string mode;                      // "" = the config's
  std::optional<int> m;                  // none = the config's
  std::string depth_source = "net";      // net or gt
  std::string gt_depth;
  // "" = the config's tracker.ego_motion (net or flow); net, flow, or gt: the true relative poses of gt_poses (an
  // upper bound)
  std::string ego_motion_source;
  std::string gt_poses;                    // TUM, one pose per frame
  std::string timestamps;
  std::optional<double> fps;             // none: a video's own frame rate (a folder's: 30)
  // Live: `frames` is a camera (core/video_input.h), or with `paced` a recording replayed at its timestamps as a
  // stand-in for one. The tracker takes the newest frame each time and drops those it has no time for.
  bool paced = false;
  // Navigation to a target (needs the centreline): a branch's end, or the centreline place nearest to a point.
  std::optional<int> target_branch;
  std::optional<Eigen::Vector3d> target_point_mm;
  // Streaming to a navigation system over OpenIGTLink: "" = none, else HOST:PORT of its server.
  std::string igtl;
  std::string igtl_device = "BronchoscopeToCT";
  bool igtl_frames = false, igtl_status = false;
};

struct TrackOutcome {
  TrackSummary summary;
  // From the first frame's decoding to the last pose: decoding and preparing the frames included, which the
  // tracker's own rate (summary) leaves out; the nets, the mesh and the outputs are not in it.
  double end_to_end_seconds = 0;
  std::string csv_path, plot_path, mosaic_path;
  std::string markups_path;  // the estimated (and true) trajectory as Slicer Markups curves
  // "latency: median M ms, p95 P ms (...)": from a frame's arrival to its pose out (sent, with --igtl).
  std::string latency_report;
  std::string igtl_report;   // the sender's summary; "" without --igtl
  std::string feed_report;   // a live feed's summary (frames arrived, tracked, dropped); "" for a recording
  bool interrupted = false;  // stopped by Ctrl-C (core/interrupt.h): the outputs hold the frames tracked until then
  // "end to end: N frames in S s (R Hz)", the line beside the summary's "tracker: ..." (scripts read both).
  std::string EndToEndReport() const;
};

TrackOutcome RunTrackJob(const TrackRequest& request);

// The config's tracker options made this run's, as the track job makes them: registration compares depth up to the
// config's z_max_mm, on no more threads than the process was given; then checked (Error naming config_path).
void FitTrackerOptionsToRun(TrackerOptions* options, double z_max_mm, const std::string& config_path);

// The timestamps in a file, one a line (s, increasing; '#' comments): Error naming the file and line otherwise.
std::vector<double> ReadTimestamps(const std::string& file);

// Timestamps of n frames: from `timestamps_file` if given, else DIR/../timestamps.txt beside a frames folder, else
// index / fps. A count that differs from n is an Error naming the file.
std::vector<double> FrameTimestamps(int n, const std::string& timestamps_file, const std::string& frames, double fps);

}  // namespace ddvnb
