#include "infer/track_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <fstream>
#include <optional>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/frame_preparation.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/markups_json.h"
#include "core/mosaic.h"
#include "core/progress.h"
#include "core/trajectory_metrics.h"
#include "core/trajectory_plot.h"
#include "core/video_input.h"
#include "core/image_io.h"
#include "core/input_guard.h"
#include "infer/flow_ego_motion.h"
#include "infer/centreline_search.h"
#include "infer/sources.h"
#include "nets/device.h"
#include "nets/trained_models.h"
#include "sim/airway_navigation.h"
#include "sim/mesh_io.h"
#include "sim/raycast_renderer.h"
#include "stream/igtl_sender.h"
#include "stream/live_feed.h"

namespace ddvnb {
namespace fs = std::filesystem;

namespace {

void CheckFrameRate(double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw Error(Cat("--fps must be a finite number > 0 (got ", fps, ")"));
}

}  // namespace

std::vector<double> ReadTimestamps(const std::string& file) {
  std::vector<double> stamps;
  std::istringstream in(ReadFile(file));
  int line = 0;
  for (std::string text; std::getline(in, text);) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos || text[0] == '#') continue;
    double t = 0;
    size_t used = 0;
    try {
      t = std::stod(text, &used);
    } catch (const std::exception&) {  // no number at all: `used` stays 0
    }
    if (used == 0 || text.find_first_not_of(" \t\r", used) != std::string::npos)
      throw Error(Cat(file, ":", line, ": not a timestamp ('", text, "')"));
    // Two frames of one time would be paired with one true pose; evaluation and the realtime schedule need order.
    if (!std::isfinite(t)) throw Error(Cat(file, ":", line, ": timestamp is not finite ('", text, "')"));
    if (!stamps.empty() && !(t > stamps.back()))
      throw Error(Cat(file, ":", line, ": timestamps must increase (", t, " after ", stamps.back(), ")"));
    stamps.push_back(t);
  }
  return stamps;
}

// The centreline a track reads: the one beside the airway mesh.
std::string CentrelineBeside(const std::string& airway) {
  return (fs::path(airway).parent_path() / "centerline.yaml").string();
}
// The true poses of a simulated sequence, beside its frames folder (the ground truth of the plot and the log).
std::string PosesBeside(const std::string& frames) {
  return (fs::path(frames).parent_path() / "poses.txt").string();
}

// A recording's frame times, beside its frames folder.
std::string TimestampsBeside(const std::string& frames) {
  return (fs::path(frames).parent_path() / "timestamps.txt").string();
}

std::vector<double> FrameTimestamps(int n, const std::string& timestamps_file, const std::string& frames, double fps) {
  std::string file = timestamps_file;
  if (file.empty() && fs::is_directory(frames)) {
    const std::string beside = TimestampsBeside(frames);
    if (fs::exists(beside)) file = beside;
  }
  if (file.empty()) {
    CheckFrameRate(fps);
    std::vector<double> stamps;
    for (int i = 0; i < n; ++i) stamps.push_back(i / fps);
    return stamps;
  }
  const std::vector<double> stamps = ReadTimestamps(file);
  if (static_cast<int>(stamps.size()) != n)
    throw Error(Cat(file, ": ", stamps.size(), " timestamps for ", n, " frames"));
  return stamps;
}

namespace {

// The files a track writes: the trajectory, and beside it OUT_frames.csv, _plot.png, _config.yaml, _mosaic.png.
std::string OutputBeside(const std::string& out, const std::string& suffix) {
  return fs::path(out).replace_extension("").string() + suffix;
}
const std::vector<std::string> kOutputsBeside = {"_frames.csv", "_plot.png", "_config.yaml", "_mosaic.png",
                                                 "_markups.mrk.json"};

// `value` with `decimals` digits after the point.
std::string Fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

// The STRING a navigation display shows: where the scope is, with a target the way there, and how far to trust it.
std::string NavigationStatus(const AirwayTree& airway, const FrameResult& result,
                             const std::optional<AirwayLocation>& target) {
  const AirwayLocation at = Locate(airway, result.world_from_cam.translation());
  const Branch& branch = airway.branches[at.branch];
  std::string status = Cat("branch ", at.branch, branch.lobe.empty() ? "" : " " + branch.lobe, ", generation ",
                           branch.generation, ", ");
  const double from_carina_mm = FromCarinaMm(airway, at);
  status += Cat(Fixed(std::abs(from_carina_mm), 1), from_carina_mm < 0 ? " mm above" : " mm beyond", " the carina");
  if (target) {
    const Guidance guidance = GuideTo(airway, at, *target);
    status += Cat(", ", Fixed(guidance.to_target_mm, 1), " mm to the target",
                  guidance.next_branch >= 0 ? Cat(", next branch ", guidance.next_branch) : std::string(", there"));
  }
  status += result.lost ? std::string("; LOST") : Cat("; confidence ", Fixed(result.confidence, 2));
  return status;
}

// "latency: median M ms, p95 P ms (what)" of the frames that have both ends.
std::string LatencyReport(const std::vector<double>& latencies_ms, const std::string& what) {
  std::vector<double> known;
  for (const double ms : latencies_ms)
    if (std::isfinite(ms)) known.push_back(ms);
  if (known.empty()) return Cat("latency: n/a (", what, ")");
  std::sort(known.begin(), known.end());
  const auto at = [&](double q) { return known[std::min(known.size() - 1, size_t(q * (known.size() - 1) + 0.5))]; };
  return Cat("latency: median ", Fixed(at(0.5), 1), " ms, p95 ", Fixed(at(0.95), 1), " ms (", what, ", ",
             known.size(), " frames)");
}

// None of them may overwrite what the track reads, named or found beside its inputs.
void CheckOutputsSpareInputs(const TrackRequest& request) {
  const std::vector<CommandInput> inputs = {
      {"--config", request.config_path},
      {"--models", request.models_dir},
      {"--airway", request.airway},
      {"the centerline.yaml beside --airway", CentrelineBeside(request.airway)},
      {"--camera", request.camera},
      {"--frames", request.frames},
      {"the poses.txt beside --frames", PosesBeside(request.frames)},
      {"the timestamps.txt beside --frames", TimestampsBeside(request.frames)},
      {"--init-pose", request.init_pose},
      {"--gt-depth", request.gt_depth},
      {"--gt-poses", request.gt_poses},
      {"--timestamps", request.timestamps}};
  CheckOutputFile("--out", request.out, inputs);
  for (const std::string& suffix : kOutputsBeside)
    CheckOutputFile(Cat("--out's ", suffix), OutputBeside(request.out, suffix), inputs);
}

// A live feed as the tracker's schedule: its first frame (taken to start from), then each time the newest.
class LiveSchedule : public FrameSchedule {
 public:
  LiveSchedule(LiveFeed& feed, int first) : feed_(feed), first_(first) {}
  std::optional<ScheduledFrame> Next(int last) override {
    const std::optional<int> index = last < 0 ? std::optional<int>(first_) : feed_.Newest(last);
    if (!index) return std::nullopt;
    return ScheduledFrame{*index, feed_.Arrived(*index)};
  }
  void Passed(int up_to) override { feed_.Release(up_to); }

 private:
  LiveFeed& feed_;
  int first_;
};

}  // namespace

std::string TrackOutcome::EndToEndReport() const {
  const size_t n = summary.frames.size();
  return Cat("end to end: ", n, " frames in ", end_to_end_seconds, " s (",
             end_to_end_seconds > 0 ? n / end_to_end_seconds : 0.0, " Hz)");
}

void FitTrackerOptionsToRun(TrackerOptions* options, double z_max_mm, const std::string& config_path) {
  options->registration.z_max_mm = z_max_mm;
  // Never more threads than the process was given (DDVNB_THREADS): runs side by side keep to their cores.
  options->registration.threads = std::min(options->registration.threads, at::get_num_threads());
  options->Check(config_path);
}

namespace {

// What a run is, as its config and command line say, before anything is loaded.
struct TrackPlan {
  explicit TrackPlan(ConfigReader reader) : config(std::move(reader)) {}
  ConfigReader config;  // --mode, --m and a live feed's schedule are among its overrides: OUT_config.yaml says what ran
  int image_size = 0;
  double z_max_mm = 0;
  torch::Device device = torch::kCPU;
  TrackerOptions options;
  std::string ego_motion_source;  // net, flow or gt
  FlowEgoMotionOptions flow_options;
  bool camera_feed = false;  // a camera, live by nature
  bool live = false;         // a camera, or a recording replayed as one (--paced)
  bool NeedsPoseNet() const { return options.mode != "r" && ego_motion_source != "gt"; }  // flow's fallback too
};

TrackPlan PlanTrack(const TrackRequest& request) {
  std::vector<std::string> overrides = request.overrides;
  if (request.fps) CheckFrameRate(*request.fps);
  const bool camera_feed = IsCameraSource(request.frames);
  if (request.paced && camera_feed)
    throw Error(Cat("--paced replays a recording (a frames folder or a video file); ", request.frames,
                    " is a camera, live already"));
  const bool live = camera_feed || request.paced;
  // On a live feed the tracker cannot wait for a registration (offline's rule): it applies it when it is done.
  if (live) overrides.push_back("tracker.schedule=realtime");
  if (!request.mode.empty()) overrides.push_back("tracker.mode=" + request.mode);
  if (request.m) {
    if (*request.m < 1) throw Error(Cat("--m must be >= 1 (got ", *request.m, ")"));
    overrides.push_back(Cat("tracker.m=", *request.m));
  }
  TrackPlan plan(ConfigReader::FromFile(request.config_path, overrides));
  plan.camera_feed = camera_feed;
  plan.live = live;
  const ConfigReader& config = plan.config;
  plan.image_size = config.Get<int>("image_size");
  plan.z_max_mm = config.Get<double>("z_max_mm");
  config.Get<std::string>("profile", "");
  plan.device = ResolveDevice(config.Get<std::string>("device", "auto"), config.source());
  const ConfigReader tracker_config = config.Section("tracker");
  if (live && (request.depth_source != "net" || request.ego_motion_source == "gt"))
    throw Error(Cat(request.frames, ": a live feed is tracked with the nets (--depth-source gt and --ego-motion-source "
                    "gt read a recording's true depth and poses)"));
  plan.options = ReadTrackerOptions(tracker_config);
  const std::string configured_ego_motion = tracker_config.Get<std::string>("ego_motion", "net");
  CheckOption(configured_ego_motion == "net" || configured_ego_motion == "flow", tracker_config.source(),
              "tracker.ego_motion", "must be net or flow", configured_ego_motion);
  plan.ego_motion_source = request.ego_motion_source.empty() ? configured_ego_motion : request.ego_motion_source;
  plan.flow_options = ReadFlowEgoMotionOptions(tracker_config);
  config.CheckNoUnknownKeys();
  FitTrackerOptionsToRun(&plan.options, plan.z_max_mm, request.config_path);
  return plan;
}

// Where the frames' depth and the motion between them come from.
struct FrameSources {
  std::shared_ptr<LiveFeed> feed;        // a live feed (or a recording paced as one); null for a recording
  std::unique_ptr<DepthSource> depth;
  std::unique_ptr<EgoMotionSource> ego;  // null with --mode r
  FlowEgoMotion* flow = nullptr;         // owned by `ego`, for its report
};

FrameSources OpenFrameSources(const TrackRequest& request, const TrackPlan& plan, const Camera& camera,
                              const FramePreparer& preparer, ResnetGenerator depth_net, PoseNet pose_net) {
  FrameSources sources;
  if (plan.live) {
    if (plan.camera_feed) {
      sources.feed = std::make_shared<LiveFeed>(request.frames, preparer);
    } else if (fs::is_directory(request.frames)) {
      sources.feed = std::make_shared<LiveFeed>(
          request.frames, preparer,
          FrameTimestamps(static_cast<int>(ListFrames(request.frames).size()), request.timestamps, request.frames,
                          request.fps.value_or(kDefaultFps)),
          request.timestamps, 0.0);
    } else {  // a video: its own frame rate unless told
      sources.feed = std::make_shared<LiveFeed>(
          request.frames, preparer,
          request.timestamps.empty() ? std::vector<double>() : ReadTimestamps(request.timestamps),
          request.timestamps, request.fps.value_or(0.0));
    }
    sources.depth = std::make_unique<NetworkDepthSource>(sources.feed, camera, depth_net, plan.image_size,
                                                         plan.z_max_mm, plan.device);
  } else if (request.depth_source == "gt") {
    if (request.gt_depth.empty()) throw Error("--depth-source gt needs --gt-depth DIR");
    sources.depth = std::make_unique<GroundTruthDepthSource>(request.gt_depth, camera, plan.image_size);
    const int maps = sources.depth->Frames();
    const size_t frames = fs::is_directory(request.frames) ? ListFrames(request.frames).size() : maps;
    if (static_cast<int>(frames) != maps)
      throw Error(Cat(request.frames, ": ", frames, " frames but ", request.gt_depth, " has ", maps, " depth maps"));
  } else {
    sources.depth = std::make_unique<NetworkDepthSource>(request.frames, camera, depth_net, plan.image_size,
                                                         plan.z_max_mm, plan.device);
  }
  if (plan.NeedsPoseNet()) {
    sources.ego = std::make_unique<PoseNetEgoMotion>(pose_net, plan.z_max_mm, plan.device);
    if (plan.ego_motion_source == "flow") {  // the pose net answers where the frames give too little texture
      const auto* network = dynamic_cast<const NetworkDepthSource*>(sources.depth.get());
      auto flow = std::make_unique<FlowEgoMotion>(
          network ? network->Store() : std::make_shared<RecordedFrames>(LoadPreparedFrames(request.frames, preparer)),
          sources.depth->DepthCamera(), preparer.SquareMask(), plan.flow_options, std::move(sources.ego));
      sources.flow = flow.get();
      sources.ego = std::move(flow);
    }
  } else if (plan.options.mode != "r") {
    if (request.gt_poses.empty()) throw Error("--ego-motion-source gt needs --gt-poses FILE");
    Trajectory truth = ReadTumTrajectory(request.gt_poses);
    if (static_cast<int>(truth.size()) != sources.depth->Frames())
      throw Error(Cat(request.gt_poses, ": ", truth.size(), " poses but ", sources.depth->Frames(), " frames"));
    sources.ego = std::make_unique<OracleEgoMotion>(std::move(truth));
  }
  return sources;
}

// A recording's timestamps, one a frame: a video's at its own frame rate unless --fps says otherwise (as when it is
// replayed), a folder's from timestamps.txt or --fps. A live feed's come with its frames (none here).
std::vector<double> RecordingTimestamps(const TrackRequest& request, bool live, int frames) {
  if (live) return {};
  double recording_fps = request.fps.value_or(kDefaultFps);
  if (!request.fps && request.timestamps.empty() && !fs::is_directory(request.frames)) {
    const double own = OpenVideoFile(request.frames).get(cv::CAP_PROP_FPS);
    if (own > 0 && std::isfinite(own)) recording_fps = own;
  }
  return FrameTimestamps(frames, request.timestamps, request.frames, recording_fps);
}

// The centreline beside the mesh: the lumen every pose is kept in, where a lost scope is searched for, and the
// trachea a track without --init-pose starts in. None beside the mesh: the track goes on without (warned), unless it
// has to start in the trachea.
std::optional<AirwayTree> LoadCentrelineBeside(const TrackRequest& request, const TriangleMesh& mesh) {
  const std::string centreline_file = CentrelineBeside(request.airway);
  std::optional<AirwayTree> airway;
  if (fs::exists(centreline_file)) {
    airway = LoadCenterline(centreline_file);
    // A centreline of another frame than the mesh (a mesh moved to CT coordinates beside its old centreline) would
    // pull every pose into the wrong place.
    Eigen::AlignedBox3d box = mesh.Bounds().cast<double>();
    box.extend(box.min() - Eigen::Vector3d::Constant(1.0)).extend(box.max() + Eigen::Vector3d::Constant(1.0));
    for (const Branch& b : airway->branches)
      if (!box.contains(b.start_mm) || !box.contains(b.end_mm))
        throw Error(Cat(centreline_file, ": branch ", b.id, " lies outside ", request.airway,
                        "'s bounds: the centreline is not of this mesh, or not in its frame"));
  }
  if (!airway && request.init_pose.empty())
    throw Error(Cat("without --init-pose the tracker starts at the trachea, which needs ", centreline_file,
                    " (ddvnb-sim airway writes one beside its mesh, also from a --branches table in the mesh's "
                    "frame, and --mesh imports a CT surface with its centreline); or give --init-pose"));
  if (!airway)
    LogWarning(Cat("no ", centreline_file, " beside --airway: poses are not kept inside the lumen and a lost "
                   "scope is searched for only around its estimate (ddvnb-sim airway writes one)"));
  return airway;
}

// --target or --target-point on the centreline; none without either.
std::optional<AirwayLocation> NavigationTarget(const TrackRequest& request, const std::optional<AirwayTree>& airway) {
  if (!request.target_branch && !request.target_point_mm) return std::nullopt;
  if (!airway) throw Error(Cat("--target and --target-point need the centreline ", CentrelineBeside(request.airway)));
  return request.target_branch ? EndOf(*airway, *request.target_branch) : Locate(*airway, *request.target_point_mm);
}

// Frame i as the depth net saw it (the first tile of the mosaic, the IMAGE a navigation display shows): the net's
// prepared frame, else the folder's image cut to the depth maps' square, else black.
class DepthNetFrames {
 public:
  DepthNetFrames(DepthSource& depth, const std::string& frames)
      : depth_(depth),
        camera_(depth.DepthCamera()),
        files_(fs::is_directory(frames) ? ListFrames(frames) : std::vector<std::string>()) {}
  cv::Mat3b operator()(int i) const {
    if (const auto* net = dynamic_cast<const NetworkDepthSource*>(&depth_)) return net->Frame(i).clone();
    if (!files_.empty()) return CenterSquareResize(ReadColorImage(files_[i]), camera_.width, cv::INTER_AREA);
    return cv::Mat3b(camera_.height, camera_.width, cv::Vec3b(0, 0, 0));
  }
  // The folder's frames (none for a video or a camera).
  size_t FolderFrames() const { return files_.size(); }

 private:
  DepthSource& depth_;
  const Camera& camera_;
  std::vector<std::string> files_;
};

// The first frame's pose: --init-pose's first, else found in the trachea from the frame and its depth.
Eigen::Isometry3d FirstPose(const TrackRequest& request, const TrackerOptions& options,
                            const std::optional<AirwayTree>& airway, DepthSource& depth, int first_frame,
                            const cv::Mat1b& mask, const RaycastRenderer& renderer, const DepthNetFrames& frame_image) {
  if (!request.init_pose.empty()) {
    const Trajectory init = ReadTumTrajectory(request.init_pose);
    if (init.empty()) throw Error(Cat(request.init_pose, ": no poses (the first one is the first frame's)"));
    return init.front().world_from_cam;
  }
  PosteriorWall rings;
  const RegistrationSummary found =
      StartAtTrachea(*airway, depth.Depth(first_frame), depth.DepthCamera(), mask, renderer, options,
                     request.start_depth_mm, frame_image(first_frame), &rings);
  if (options.search.start_roll == "rings") LogInfo("the first frame's rings: " + rings.BriefReport());
  LogInfo("initialisation at the trachea: " + found.BriefReport());
  return found.world_from_cam;
}

// The OpenIGTLink sender of --igtl; null without it.
std::unique_ptr<IgtlSender> OpenIgtlSender(const TrackRequest& request, const std::optional<AirwayTree>& airway) {
  if (request.igtl.empty()) return nullptr;
  IgtlSenderOptions igtl = ParseIgtlAddress(request.igtl);
  if (request.igtl_device.empty() || request.igtl_device.size() > 20)
    throw Error(Cat("--igtl-device must be 1-20 characters (OpenIGTLink's device name; got '", request.igtl_device,
                    "')"));
  if (request.igtl_status && !airway)
    throw Error(Cat("--igtl-status needs the centreline ", CentrelineBeside(request.airway)));
  igtl.transform_device = request.igtl_device;
  return std::make_unique<IgtlSender>(igtl);
}

// Per frame tracked, from its arrival to its pose out, or on the socket where `sent` (NaN where it was not sent).
std::vector<double> LatenciesMs(const TrackSummary& summary,
                                const std::vector<std::chrono::steady_clock::time_point>* sent) {
  std::vector<double> latency_ms;
  for (const FrameResult& f : summary.frames) {
    const auto out = sent ? (*sent)[f.frame] : f.reported;
    latency_ms.push_back(out == std::chrono::steady_clock::time_point()
                             ? std::numeric_limits<double>::quiet_NaN()
                             : std::chrono::duration<double, std::milli>(out - f.arrived).count());
  }
  return latency_ms;
}

// OUT_frames.csv: a row a frame tracked; with the centreline where the scope is, with a target the way there.
std::string FramesCsv(const TrackSummary& summary, const std::vector<double>& stamps, const std::string& mode,
                      const std::optional<AirwayTree>& airway, const std::optional<AirwayLocation>& target,
                      const std::vector<double>& latency_ms) {
  std::ostringstream csv;
  csv << "timestamp,mode,ncc,guess_ncc,registered,lost,confidence,searched,outside_mm,depth_ms,ego_ms,registration_ms,"
         "step_axial_mm,step_lateral_mm,axial_share,axial_gain";
  if (airway) csv << ",branch,generation,lobe,from_carina_mm";
  if (target) csv << ",to_target_mm,next_branch";
  csv << ",latency_ms\n";
  for (size_t i = 0; i < summary.frames.size(); ++i) {
    const FrameResult& f = summary.frames[i];
    csv << FormatExact(stamps[i]) << ',' << mode << ',' << f.ncc << ',' << f.guess_ncc << ',' << f.registered << ','
        << f.lost << ',' << f.confidence << ',' << f.searched << ',' << f.outside_mm << ',' << f.depth_ms << ','
        << f.ego_ms << ',' << f.registration_ms << ',' << f.step_axial_mm << ',' << f.step_lateral_mm << ','
        << f.axial_share << ',' << f.axial_gain;
    if (airway) {
      const AirwayLocation at = Locate(*airway, f.world_from_cam.translation());
      const Branch& branch = airway->branches[at.branch];
      csv << ',' << at.branch << ',' << branch.generation << ',' << branch.lobe << ',' << FromCarinaMm(*airway, at);
      if (target) {
        const Guidance guidance = GuideTo(*airway, at, *target);
        csv << ',' << guidance.to_target_mm << ',' << guidance.next_branch;
      }
    }
    csv << ',';
    if (std::isfinite(latency_ms[i])) csv << latency_ms[i];  // empty: not sent
    csv << '\n';
  }
  return csv.str();
}

// The true poses of the frames tracked, at the estimate's timestamps, when the frames come from a simulated sequence
// of this airway: the poses beside them, one a frame, within the mesh's bounds. Poses of another world (the mesh
// moved to CT coordinates, or an EM tracker's) are left out (warned), not taken as the truth.
Trajectory TruthOfTrackedFrames(const std::string& frames, const std::string& poses, const TriangleMesh& mesh,
                                size_t recorded_frames, const TrackSummary& summary,
                                const std::vector<double>& tracked_stamps) {
  if (!fs::is_directory(frames) || !fs::exists(poses)) return {};
  const Trajectory truth = ReadTumTrajectory(poses);
  if (truth.empty()) return {};
  const Eigen::AlignedBox3d mesh_box = mesh.Bounds().cast<double>();
  const bool inside = std::all_of(truth.begin(), truth.end(), [&](const StampedPose& p) {
    return mesh_box.contains(p.world_from_cam.translation());
  });
  if (truth.size() != recorded_frames || !inside) {
    LogWarning(Cat(poses, ": not taken as ground truth (", truth.size(), " poses for ", recorded_frames, " frames",
                   inside ? "" : ", not all within the airway mesh's bounds", ")"));
    return {};
  }
  // Those of the frames tracked (all, those before an interrupt, or a live feed's taken); --timestamps may replay
  // them at another rate.
  Trajectory tracked;
  for (size_t k = 0; k < summary.frames.size(); ++k)
    tracked.push_back({tracked_stamps[k], truth[summary.frames[k].frame].world_from_cam});
  return tracked;
}

// The plot: the trajectories over the centreline in grey, the route to the target in blue.
cv::Mat3b DrawTrajectoryPlot(const Trajectory& estimate, const Trajectory& truth, const TriangleMesh& mesh,
                             const std::optional<AirwayTree>& airway, const std::optional<AirwayLocation>& target) {
  std::vector<Segment3d> centreline;
  std::vector<cv::Scalar> colors;
  if (airway) {
    const std::vector<int> route = target ? airway->RouteTo(target->branch) : std::vector<int>();
    for (const Branch& b : airway->branches) {
      const bool on_route = std::find(route.begin(), route.end(), b.id) != route.end();
      const std::vector<CenterlinePoint> axis = b.AxisPoints();
      for (size_t k = 1; k < axis.size(); ++k) {
        centreline.emplace_back(axis[k - 1].position_mm, axis[k].position_mm);
        colors.push_back(on_route ? cv::Scalar(220, 120, 30) : cv::Scalar(200, 200, 200));
      }
    }
  }
  return PlotTrajectories(estimate, truth, centreline, mesh.vertices, 400, colors);
}

// The same for Slicer, beside the model: the estimate in orange, the truth in green.
void WriteTrajectoryMarkups(const std::string& path, const Trajectory& estimate, const Trajectory& truth,
                            const std::string& estimate_description, const std::string& truth_description) {
  const auto positions = [](const Trajectory& poses) {
    std::vector<Eigen::Vector3d> points;
    for (const StampedPose& p : poses) points.push_back(p.world_from_cam.translation());
    return points;
  };
  std::vector<MarkupsCurve> curves = {{"estimate", positions(estimate), {1.0, 0.5, 0.0}, estimate_description}};
  if (!truth.empty()) curves.push_back({"truth", positions(truth), {0.2, 0.8, 0.2}, truth_description});
  WriteMarkupsJson(path, curves);
}

// Of a stream of unknown length, at most 2 * kept items spread evenly over it (every stride-th, the stride
// doubling as it goes): the frames a live track's mosaic is drawn from once the feed has let them go.
class EvenlySpacedKeeper {
 public:
  explicit EvenlySpacedKeeper(int kept) : kept_(kept) {}
  void Offer(int position, const cv::Mat3b& image) {
    if (position % stride_ != 0) return;
    items_.emplace_back(position, image);
    if (static_cast<int>(items_.size()) < 2 * kept_) return;
    stride_ *= 2;
    std::vector<std::pair<int, cv::Mat3b>> thinned;
    for (auto& item : items_)
      if (item.first % stride_ == 0) thinned.push_back(std::move(item));
    items_ = std::move(thinned);
  }
  // The positions kept and their images, in order.
  const std::vector<std::pair<int, cv::Mat3b>>& Items() const { return items_; }

 private:
  int kept_, stride_ = 1;
  std::vector<std::pair<int, cv::Mat3b>> items_;
};

// Six evenly spaced frames tracked: frame | estimated depth | depth rendered at the estimated pose. A live feed's
// from those kept as it went (it has let the others go).
cv::Mat3b DrawMosaic(const FrameSources& sources, const EvenlySpacedKeeper& kept_frames,
                     const DepthNetFrames& frame_image, const Trajectory& estimate, const RaycastRenderer& renderer,
                     double z_max_mm) {
  const Camera& depth_camera = sources.depth->DepthCamera();
  std::vector<cv::Mat3b> tiles;
  const auto add_tiles = [&](const cv::Mat3b& image, const cv::Mat1f& estimated_depth, int position) {
    tiles.push_back(image);
    tiles.push_back(ColorizeDepth(estimated_depth, z_max_mm));
    tiles.push_back(ColorizeDepth(renderer.RenderDepth(depth_camera, estimate[position].world_from_cam), z_max_mm));
  };
  if (sources.feed) {
    const auto& kept = kept_frames.Items();
    auto& network = dynamic_cast<NetworkDepthSource&>(*sources.depth);
    for (const int k : EvenlySpacedFrames(static_cast<int>(kept.size()), 6))
      add_tiles(kept[k].second, network.DepthOf(kept[k].second), kept[k].first);
  } else {
    for (const int i : EvenlySpacedFrames(static_cast<int>(estimate.size()), 6))
      add_tiles(frame_image(i), sources.depth->Depth(i), i);
  }
  return TileImages(tiles, 3, std::min(depth_camera.width, 160));
}

// The nets the request needs (none for the true depth and ego-motion), loaded before the end-to-end clock starts:
// it times what a user waits for per video.
struct TrackNets {
  ResnetGenerator depth{nullptr};
  PoseNet pose{nullptr};
};

TrackNets LoadTrackNets(const TrackRequest& request, const TrackPlan& plan) {
  if ((request.depth_source == "net" || plan.NeedsPoseNet()) && request.models_dir.empty())
    throw Error(Cat("--models is needed with --depth-source ", request.depth_source, " --mode ", plan.options.mode,
                    " --ego-motion-source ", plan.ego_motion_source));
  TrackNets nets;
  if (request.depth_source != "gt")
    nets.depth = LoadTrainedDepthNet(request.models_dir, plan.image_size, plan.z_max_mm);
  if (plan.NeedsPoseNet()) nets.pose = LoadTrainedPoseNet(request.models_dir, plan.image_size, plan.z_max_mm);
  return nets;
}

// The first frame (a live feed's first to arrive) is where the track starts: its pose is given or found.
int FirstFrame(const TrackRequest& request, LiveFeed* feed) {
  if (!feed) return 0;
  const std::optional<int> first = feed->Newest(-1);
  if (!first) throw Error(Cat(request.frames, ": no frames", Interrupted() ? " before the interrupt" : ""));
  return *first;
}

// The frames tracked, as the outputs need them: their timestamps and, on a live feed (which lets each frame go once
// tracked), the frames kept for the mosaic.
struct TrackedFrames {
  std::vector<double> stamps;
  EvenlySpacedKeeper mosaic_frames{6};
};

// The summary lines after a track (an interrupt, the live feed, the flow, the sender, the latency); the latency of
// each frame tracked.
std::vector<double> ReportTrack(const TrackPlan& plan, int frames, const FrameSources& sources, IgtlSender* sender,
                                TrackOutcome* outcome) {
  const TrackSummary& summary = outcome->summary;
  const int n = static_cast<int>(summary.frames.size());
  const int last_frame = summary.frames.back().frame;
  outcome->interrupted = plan.live ? Interrupted() : n < frames;
  if (outcome->interrupted)
    LogWarning(Cat("interrupted after frame ", last_frame, plan.live ? "" : Cat(" of ", frames), ": writing the ", n,
                   " frames tracked"));
  if (sources.feed) {
    outcome->feed_report = sources.feed->Summary().BriefReport();
    LogInfo(outcome->feed_report);
  }
  if (sources.flow) LogInfo(sources.flow->Stats().BriefReport());
  std::vector<std::chrono::steady_clock::time_point> sent;
  if (sender) {
    outcome->igtl_report = sender->Close().BriefReport();
    sent = sender->TransformSentTimes(last_frame + 1);
  }
  const std::vector<double> latency_ms = LatenciesMs(summary, sender ? &sent : nullptr);
  outcome->latency_report =
      LatencyReport(latency_ms, sender ? "a frame's arrival to its pose on the socket" : "a frame's arrival to its pose");
  return latency_ms;
}

// What a track ran in: the model, its renderer, the centreline beside it and the target on it.
struct TrackModel {
  const TriangleMesh& mesh;
  const RaycastRenderer& renderer;
  const std::optional<AirwayTree>& airway;
  const std::optional<AirwayLocation>& target;
};

// The trajectory, _frames.csv, _config.yaml, the plot, the markups and the mosaic, each written whole under its
// name; against the truth beside the frames, where there is one, the accuracy in the log.
void WriteTrackOutputs(const TrackRequest& request, const TrackPlan& plan, const TrackModel& model,
                       const FrameSources& sources, const DepthNetFrames& frame_image, const TrackedFrames& tracked,
                       const std::vector<double>& latency_ms, TrackOutcome* outcome) {
  const TrackerOptions& options = plan.options;
  const TrackSummary& summary = outcome->summary;
  Trajectory estimate;
  for (size_t i = 0; i < summary.frames.size(); ++i)
    estimate.push_back({tracked.stamps[i], summary.frames[i].world_from_cam});
  WriteTumTrajectory(request.out, estimate,
                     Cat("ddvnb-infer track, mode ", options.mode, ", m ", options.m, ", depth ", request.depth_source,
                         ", ego-motion ", options.mode == "r" ? "none" : plan.ego_motion_source, "\n",
                         summary.BriefReport(), "\n", outcome->EndToEndReport()));
  outcome->csv_path = OutputBeside(request.out, "_frames.csv");
  outcome->plot_path = OutputBeside(request.out, "_plot.png");
  WriteFileAtomically(outcome->csv_path,
                      FramesCsv(summary, tracked.stamps, options.mode, model.airway, model.target, latency_ms));
  plan.config.SaveEffective(OutputBeside(request.out, "_config.yaml"));

  const std::string poses = PosesBeside(request.frames);
  const Trajectory truth =
      TruthOfTrackedFrames(request.frames, poses, model.mesh, frame_image.FolderFrames(), summary, tracked.stamps);
  WriteImage(outcome->plot_path, DrawTrajectoryPlot(estimate, truth, model.mesh, model.airway, model.target));
  outcome->markups_path = OutputBeside(request.out, "_markups.mrk.json");
  WriteTrajectoryMarkups(outcome->markups_path, estimate, truth,
                         Cat("ddvnb-infer track, mode ", options.mode, ", ", request.frames), poses);
  outcome->mosaic_path = OutputBeside(request.out, "_mosaic.png");
  WriteImage(outcome->mosaic_path,
             DrawMosaic(sources, tracked.mosaic_frames, frame_image, estimate, model.renderer, plan.z_max_mm));
  if (!truth.empty()) {
    std::string table = EvaluateTrajectory(truth, estimate).Table();
    if (model.airway)
      table += GroupTable(EvaluateTrajectoryGroups(truth, estimate, GenerationGroups(*model.airway, truth),
                                                   GenerationGroupNames()),
                          "generation");
    LogInfo("against " + poses + ":\n" + table);
  }
}

}  // namespace

TrackOutcome RunTrackJob(const TrackRequest& request) {
  CheckOutputsSpareInputs(request);
  const TrackPlan plan = PlanTrack(request);
  const Camera camera = LoadCamera(request.camera);
  const TriangleMesh mesh = LoadMesh(request.airway);
  const RaycastRenderer renderer(mesh);
  const TrackNets nets = LoadTrackNets(request, plan);
  // Frames as the nets take them (undistorted, masked, square at image_size); its maps made once.
  const FramePreparer preparer(camera, plan.image_size);
  const auto decoding_started = std::chrono::steady_clock::now();
  const FrameSources sources = OpenFrameSources(request, plan, camera, preparer, nets.depth, nets.pose);
  DepthSource& depth = *sources.depth;
  LiveFeed* feed = sources.feed.get();
  const std::vector<double> stamps = RecordingTimestamps(request, plan.live, depth.Frames());
  const std::optional<AirwayTree> airway = LoadCentrelineBeside(request, mesh);
  const std::optional<AirwayLocation> target = NavigationTarget(request, airway);

  const cv::Mat1b& mask = preparer.SquareMask();  // the scope mask at the depth maps' size
  const int first_frame = FirstFrame(request, feed);
  const DepthNetFrames frame_image(depth, request.frames);
  const Eigen::Isometry3d initial =
      FirstPose(request, plan.options, airway, depth, first_frame, mask, renderer, frame_image);

  const std::unique_ptr<IgtlSender> sender = OpenIgtlSender(request, airway);
  const auto stream = [&](int i, double stamp, const FrameResult& result) {
    if (!sender) return;
    sender->SendTransform(i, stamp, result.world_from_cam);
    if (request.igtl_frames) sender->SendImage(stamp, frame_image(i));
    if (request.igtl_status) sender->SendString(stamp, NavigationStatus(*airway, result, target));
  };

  TrackedFrames tracked;
  std::optional<LiveSchedule> live_schedule;
  if (feed) live_schedule.emplace(*feed, first_frame);
  // From here Ctrl-C stops the track and keeps what it has done; before, there is nothing to keep and it ends the
  // command as any other's does (tests wait for the handler to tell that tracking has begun).
  CatchInterrupts();
  ProgressBar bar("track", plan.live ? 0 : depth.Frames(), "frame");
  TrackOutcome outcome;
  outcome.summary = Track(
      depth, sources.ego.get(), renderer, initial, plan.options, mask,
      [&](int i, const FrameResult& result) {
        const double stamp = feed ? feed->Timestamp(i) : stamps[i];
        tracked.stamps.push_back(stamp);
        stream(i, stamp, result);
        if (feed) tracked.mosaic_frames.Offer(static_cast<int>(tracked.stamps.size()) - 1, frame_image(i));
        const int dropped = i + 1 - static_cast<int>(tracked.stamps.size()) - first_frame;
        bar.Update(i + 1, dropped > 0 ? Cat(dropped, " dropped") : "");
        return !Interrupted();
      },
      airway ? &*airway : nullptr, live_schedule ? &*live_schedule : nullptr);
  outcome.end_to_end_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - decoding_started).count();
  bar.Finish(outcome.summary.BriefReport());
  const std::vector<double> latency_ms = ReportTrack(plan, depth.Frames(), sources, sender.get(), &outcome);
  WriteTrackOutputs(request, plan, {mesh, renderer, airway, target}, sources, frame_image, tracked, latency_ms,
                    &outcome);
  return outcome;
}

}  // namespace ddvnb
