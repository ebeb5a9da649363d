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

std::vector<double> FrameTimestamps(int n, const std::string& timestamps_file, const std::string& frames, double fps) {
  std::string file = timestamps_file;
  if (file.empty() && fs::is_directory(frames)) {
    const fs::path beside = fs::path(frames).parent_path() / "timestamps.txt";
    if (fs::exists(beside)) file = beside.string();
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
  const fs::path frames_parent = fs::path(request.frames).parent_path();
  const std::vector<CommandInput> inputs = {
      {"--config", request.config_path},
      {"--models", request.models_dir},
      {"--airway", request.airway},
      {"the centerline.yaml beside --airway", (fs::path(request.airway).parent_path() / "centerline.yaml").string()},
      {"--camera", request.camera},
      {"--frames", request.frames},
      {"the poses.txt beside --frames", (frames_parent / "poses.txt").string()},
      {"the timestamps.txt beside --frames", (frames_parent / "timestamps.txt").string()},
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

TrackOutcome RunTrackJob(const TrackRequest& request) {
  CheckOutputsSpareInputs(request);
  // --mode and --m are overrides like --set, so that OUT_config.yaml records what ran.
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
  const ConfigReader config = ConfigReader::FromFile(request.config_path, overrides);
  const int image_size = config.Get<int>("image_size");
  const double z_max_mm = config.Get<double>("z_max_mm");
  config.Get<std::string>("profile", "");
  const torch::Device device = ResolveDevice(config.Get<std::string>("device", "auto"), config.source());
  const ConfigReader tracker_config = config.Section("tracker");
  if (live && (request.depth_source != "net" || request.ego_motion_source == "gt"))
    throw Error(Cat(request.frames, ": a live feed is tracked with the nets (--depth-source gt and --ego-motion-source "
                    "gt read a recording's true depth and poses)"));
  TrackerOptions options = ReadTrackerOptions(tracker_config);
  const std::string configured_ego_motion = tracker_config.Get<std::string>("ego_motion", "net");
  CheckOption(configured_ego_motion == "net" || configured_ego_motion == "flow", tracker_config.source(),
              "tracker.ego_motion", "must be net or flow", configured_ego_motion);
  const std::string ego_motion_source =
      request.ego_motion_source.empty() ? configured_ego_motion : request.ego_motion_source;
  const FlowEgoMotionOptions flow_options = ReadFlowEgoMotionOptions(tracker_config);
  config.CheckNoUnknownKeys();
  FitTrackerOptionsToRun(&options, z_max_mm, request.config_path);

  const Camera camera = LoadCamera(request.camera);
  const TriangleMesh mesh = LoadMesh(request.airway);
  const RaycastRenderer renderer(mesh);
  const bool needs_pose_net = options.mode != "r" && ego_motion_source != "gt";  // flow's fallback too
  if ((request.depth_source == "net" || needs_pose_net) && request.models_dir.empty())
    throw Error(Cat("--models is needed with --depth-source ", request.depth_source, " --mode ", options.mode,
                    " --ego-motion-source ", ego_motion_source));

  // The nets are loaded before the end-to-end clock starts: it times what a user waits for per video.
  ResnetGenerator depth_net{nullptr};
  if (request.depth_source != "gt") depth_net = LoadTrainedDepthNet(request.models_dir, image_size, z_max_mm);
  PoseNet pose_net{nullptr};
  if (needs_pose_net) pose_net = LoadTrainedPoseNet(request.models_dir, image_size, z_max_mm);
  // Frames as the nets take them (undistorted, masked, square at image_size); its maps made once.
  const FramePreparer preparer(camera, image_size);
  const auto decoding_started = std::chrono::steady_clock::now();
  std::unique_ptr<DepthSource> depth;
  std::shared_ptr<LiveFeed> feed;
  if (live) {
    if (camera_feed) {
      feed = std::make_shared<LiveFeed>(request.frames, preparer);
    } else if (fs::is_directory(request.frames)) {
      feed = std::make_shared<LiveFeed>(
          request.frames, preparer,
          FrameTimestamps(static_cast<int>(ListFrames(request.frames).size()), request.timestamps, request.frames,
                          request.fps.value_or(kDefaultFps)),
          request.timestamps, 0.0);
    } else {  // a video: its own frame rate unless told
      feed = std::make_shared<LiveFeed>(
          request.frames, preparer,
          request.timestamps.empty() ? std::vector<double>() : ReadTimestamps(request.timestamps),
          request.timestamps, request.fps.value_or(0.0));
    }
    depth = std::make_unique<NetworkDepthSource>(feed, camera, depth_net, image_size, z_max_mm, device);
  } else if (request.depth_source == "gt") {
    if (request.gt_depth.empty()) throw Error("--depth-source gt needs --gt-depth DIR");
    depth = std::make_unique<GroundTruthDepthSource>(request.gt_depth, camera, image_size);
    const size_t frames = fs::is_directory(request.frames) ? ListFrames(request.frames).size() : depth->Frames();
    if (static_cast<int>(frames) != depth->Frames())
      throw Error(Cat(request.frames, ": ", frames, " frames but ", request.gt_depth, " has ", depth->Frames(),
                      " depth maps"));
  } else {
    depth = std::make_unique<NetworkDepthSource>(request.frames, camera, depth_net, image_size, z_max_mm, device);
  }
  std::unique_ptr<EgoMotionSource> ego;
  FlowEgoMotion* flow = nullptr;  // owned by `ego`, for its report
  if (needs_pose_net) {
    ego = std::make_unique<PoseNetEgoMotion>(pose_net, z_max_mm, device);
    if (ego_motion_source == "flow") {  // the pose net answers where the frames give too little texture
      const auto* network = dynamic_cast<const NetworkDepthSource*>(depth.get());
      auto flow_source = std::make_unique<FlowEgoMotion>(
          network ? network->Store() : std::make_shared<RecordedFrames>(LoadPreparedFrames(request.frames, preparer)),
          depth->DepthCamera(), preparer.SquareMask(), flow_options, std::move(ego));
      flow = flow_source.get();
      ego = std::move(flow_source);
    }
  } else if (options.mode != "r") {
    if (request.gt_poses.empty()) throw Error("--ego-motion-source gt needs --gt-poses FILE");
    Trajectory truth = ReadTumTrajectory(request.gt_poses);
    if (static_cast<int>(truth.size()) != depth->Frames())
      throw Error(Cat(request.gt_poses, ": ", truth.size(), " poses but ", depth->Frames(), " frames"));
    ego = std::make_unique<OracleEgoMotion>(std::move(truth));
  }
  // A live feed's timestamps come with its frames; a video's are at its own frame rate unless --fps says otherwise
  // (as when it is replayed), a folder's from timestamps.txt or --fps.
  double recording_fps = request.fps.value_or(kDefaultFps);
  if (!live && !request.fps && request.timestamps.empty() && !fs::is_directory(request.frames)) {
    const double own = OpenVideoFile(request.frames).get(cv::CAP_PROP_FPS);
    if (own > 0 && std::isfinite(own)) recording_fps = own;
  }
  const std::vector<double> stamps =
      live ? std::vector<double>()
           : FrameTimestamps(depth->Frames(), request.timestamps, request.frames, recording_fps);

  // The centreline beside the mesh: the lumen every pose is kept in, where a lost scope is searched for, and the
  // trachea a track without --init-pose starts in.
  const fs::path centreline_file = fs::path(request.airway).parent_path() / "centerline.yaml";
  std::optional<AirwayTree> airway;
  if (fs::exists(centreline_file)) {
    airway = LoadCenterline(centreline_file.string());
    // A centreline of another frame than the mesh (a mesh moved to CT coordinates beside its old centreline) would
    // pull every pose into the wrong place.
    Eigen::AlignedBox3d box = mesh.Bounds().cast<double>();
    box.extend(box.min() - Eigen::Vector3d::Constant(1.0)).extend(box.max() + Eigen::Vector3d::Constant(1.0));
    for (const Branch& b : airway->branches)
      if (!box.contains(b.start_mm) || !box.contains(b.end_mm))
        throw Error(Cat(centreline_file.string(), ": branch ", b.id, " lies outside ", request.airway,
                        "'s bounds: the centreline is not of this mesh, or not in its frame"));
  }
  if (!airway && request.init_pose.empty())
    throw Error(Cat("without --init-pose the tracker starts at the trachea, which needs ", centreline_file.string(),
                    " (ddvnb-sim airway writes one beside its mesh, also from a --branches table in the mesh's "
                    "frame, and --mesh imports a CT surface with its centreline); or give --init-pose"));
  if (!airway)
    LogWarning(Cat("no ", centreline_file.string(), " beside --airway: poses are not kept inside the lumen and a lost "
                   "scope is searched for only around its estimate (ddvnb-sim airway writes one)"));

  std::optional<AirwayLocation> target;
  if (request.target_branch || request.target_point_mm) {
    if (!airway) throw Error(Cat("--target and --target-point need the centreline ", centreline_file.string()));
    target = request.target_branch ? EndOf(*airway, *request.target_branch) : Locate(*airway, *request.target_point_mm);
  }

  const cv::Mat1b& mask = preparer.SquareMask();  // the scope mask at the depth maps' size
  // The first frame (a live feed's first to arrive) is where the track starts: its pose is given or found.
  int first_frame = 0;
  if (feed) {
    const std::optional<int> first = feed->Newest(-1);
    if (!first) throw Error(Cat(request.frames, ": no frames", Interrupted() ? " before the interrupt" : ""));
    first_frame = *first;
  }
  // Frame i as the depth net saw it (the first tile of the mosaic, the IMAGE a navigation display shows).
  const Camera& depth_camera = depth->DepthCamera();
  const std::vector<std::string> frame_files =
      fs::is_directory(request.frames) ? ListFrames(request.frames) : std::vector<std::string>();
  const auto frame_image = [&](int i) {
    if (const auto* net = dynamic_cast<const NetworkDepthSource*>(depth.get())) return net->Frame(i).clone();
    if (!frame_files.empty())
      return cv::Mat3b(CenterSquareResize(ReadColorImage(frame_files[i]), depth_camera.width, cv::INTER_AREA));
    return cv::Mat3b(depth_camera.height, depth_camera.width, cv::Vec3b(0, 0, 0));
  };

  Eigen::Isometry3d initial;
  if (!request.init_pose.empty()) {
    const Trajectory init = ReadTumTrajectory(request.init_pose);
    if (init.empty()) throw Error(Cat(request.init_pose, ": no poses (the first one is the first frame's)"));
    initial = init.front().world_from_cam;
  } else {
    PosteriorWall rings;
    const RegistrationSummary found = StartAtTrachea(*airway, depth->Depth(first_frame), depth->DepthCamera(), mask,
                                                     renderer, options, request.start_depth_mm,
                                                     frame_image(first_frame), &rings);
    if (options.search.start_roll == "rings") LogInfo("the first frame's rings: " + rings.BriefReport());
    LogInfo("initialisation at the trachea: " + found.BriefReport());
    initial = found.world_from_cam;
  }

  std::unique_ptr<IgtlSender> sender;
  if (!request.igtl.empty()) {
    IgtlSenderOptions igtl = ParseIgtlAddress(request.igtl);
    if (request.igtl_device.empty() || request.igtl_device.size() > 20)
      throw Error(Cat("--igtl-device must be 1-20 characters (OpenIGTLink's device name; got '", request.igtl_device,
                      "')"));
    if (request.igtl_status && !airway)
      throw Error(Cat("--igtl-status needs the centreline ", centreline_file.string()));
    igtl.transform_device = request.igtl_device;
    sender = std::make_unique<IgtlSender>(igtl);
  }
  const auto stream = [&](int i, double stamp, const FrameResult& result) {
    if (!sender) return;
    sender->SendTransform(i, stamp, result.world_from_cam);
    if (request.igtl_frames) sender->SendImage(stamp, frame_image(i));
    if (request.igtl_status)
      sender->SendString(stamp, NavigationStatus(*airway, result, target));
  };

  // A live feed lets each frame go once tracked: its timestamp, and frames for the mosaic, are kept as it goes.
  std::vector<double> tracked_stamps;
  EvenlySpacedKeeper mosaic_frames(6);
  std::optional<LiveSchedule> live_schedule;
  if (feed) live_schedule.emplace(*feed, first_frame);
  ProgressBar bar("track", live ? 0 : depth->Frames(), "frame");
  TrackOutcome outcome;
  outcome.summary = Track(
      *depth, ego.get(), renderer, initial, options, mask,
      [&](int i, const FrameResult& result) {
        const double stamp = feed ? feed->Timestamp(i) : stamps[i];
        tracked_stamps.push_back(stamp);
        stream(i, stamp, result);
        if (feed) mosaic_frames.Offer(static_cast<int>(tracked_stamps.size()) - 1, frame_image(i));
        const int dropped = i + 1 - static_cast<int>(tracked_stamps.size()) - first_frame;
        bar.Update(i + 1, dropped > 0 ? Cat(dropped, " dropped") : "");
        return !Interrupted();
      },
      airway ? &*airway : nullptr, live_schedule ? &*live_schedule : nullptr);
  outcome.end_to_end_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - decoding_started).count();
  bar.Finish(outcome.summary.BriefReport());
  const int n = static_cast<int>(outcome.summary.frames.size());
  const int last_frame = outcome.summary.frames.back().frame;
  outcome.interrupted = live ? Interrupted() : n < depth->Frames();
  if (outcome.interrupted)
    LogWarning(Cat("interrupted after frame ", last_frame, live ? "" : Cat(" of ", depth->Frames()), ": writing the ", n,
                   " frames tracked"));
  if (feed) {
    outcome.feed_report = feed->Summary().BriefReport();
    LogInfo(outcome.feed_report);
  }
  if (flow) LogInfo(flow->Stats().BriefReport());
  // Latency: from a frame's arrival to its pose out, or on the socket with --igtl (NaN where it was not sent).
  std::vector<double> latency_ms(n);
  std::vector<std::chrono::steady_clock::time_point> sent;
  if (sender) {
    outcome.igtl_report = sender->Close().BriefReport();
    sent = sender->TransformSentTimes(last_frame + 1);
  }
  for (int i = 0; i < n; ++i) {
    const FrameResult& f = outcome.summary.frames[i];
    const auto out = sender ? sent[f.frame] : f.reported;
    latency_ms[i] = out == std::chrono::steady_clock::time_point()
                        ? std::numeric_limits<double>::quiet_NaN()
                        : std::chrono::duration<double, std::milli>(out - f.arrived).count();
  }
  outcome.latency_report =
      LatencyReport(latency_ms, sender ? "a frame's arrival to its pose on the socket" : "a frame's arrival to its pose");

  Trajectory estimate;
  std::ostringstream csv;
  csv << "timestamp,mode,ncc,guess_ncc,registered,lost,confidence,searched,outside_mm,depth_ms,ego_ms,registration_ms";
  if (airway) csv << ",branch,generation,lobe,from_carina_mm";
  if (target) csv << ",to_target_mm,next_branch";
  csv << ",latency_ms\n";
  for (size_t i = 0; i < outcome.summary.frames.size(); ++i) {
    const FrameResult& f = outcome.summary.frames[i];
    estimate.push_back({tracked_stamps[i], f.world_from_cam});
    csv << FormatExact(tracked_stamps[i]) << ',' << options.mode << ',' << f.ncc << ',' << f.guess_ncc << ',' << f.registered
        << ',' << f.lost << ',' << f.confidence << ',' << f.searched << ',' << f.outside_mm << ',' << f.depth_ms << ',' << f.ego_ms << ','
        << f.registration_ms;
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
  WriteTumTrajectory(request.out, estimate,
                     Cat("ddvnb-infer track, mode ", options.mode, ", m ", options.m, ", depth ", request.depth_source,
                         ", ego-motion ", options.mode == "r" ? "none" : ego_motion_source, "\n",
                         outcome.summary.BriefReport(), "\n", outcome.EndToEndReport()));
  outcome.csv_path = OutputBeside(request.out, "_frames.csv");
  outcome.plot_path = OutputBeside(request.out, "_plot.png");
  WriteFileAtomically(outcome.csv_path, csv.str());
  config.SaveEffective(OutputBeside(request.out, "_config.yaml"));

  // Ground truth for the plot and a summary, when the frames come from a simulated sequence of this airway: the
  // poses beside them, one a frame, within the mesh's bounds. Poses of another world (the mesh moved to CT
  // coordinates, or an EM tracker's) are left out, not drawn as the truth.
  Trajectory truth;
  const fs::path poses = fs::path(request.frames).parent_path() / "poses.txt";
  if (fs::is_directory(request.frames) && fs::exists(poses)) truth = ReadTumTrajectory(poses.string());
  if (!truth.empty()) {
    const Eigen::AlignedBox3d mesh_box = mesh.Bounds().cast<double>();
    const bool inside = std::all_of(truth.begin(), truth.end(), [&](const StampedPose& p) {
      return mesh_box.contains(p.world_from_cam.translation());
    });
    const size_t recorded = frame_files.size();
    if (truth.size() != recorded || !inside) {
      LogWarning(Cat(poses.string(), ": not taken as ground truth (", truth.size(), " poses for ", recorded,
                     " frames", inside ? "" : ", not all within the airway mesh's bounds", ")"));
      truth.clear();
    } else {  // the poses of the frames tracked (all, those before an interrupt, or a live feed's taken), at the
              // estimate's timestamps (--timestamps may replay them at another rate)
      Trajectory tracked;
      for (int k = 0; k < n; ++k)
        tracked.push_back({tracked_stamps[k], truth[outcome.summary.frames[k].frame].world_from_cam});
      truth = std::move(tracked);
    }
  }
  // The centreline in grey, the route to the target in blue.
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
  WriteImage(outcome.plot_path, PlotTrajectories(estimate, truth, centreline, mesh.vertices, 400, colors));
  // The same for Slicer, beside the model: the estimate in orange, the truth in green.
  const auto positions = [](const Trajectory& poses) {
    std::vector<Eigen::Vector3d> points;
    for (const StampedPose& p : poses) points.push_back(p.world_from_cam.translation());
    return points;
  };
  std::vector<MarkupsCurve> curves = {{"estimate", positions(estimate), {1.0, 0.5, 0.0},
                                       Cat("ddvnb-infer track, mode ", options.mode, ", ", request.frames)}};
  if (!truth.empty()) curves.push_back({"truth", positions(truth), {0.2, 0.8, 0.2}, poses.string()});
  outcome.markups_path = OutputBeside(request.out, "_markups.mrk.json");
  WriteMarkupsJson(outcome.markups_path, curves);

  // Mosaic of six evenly spaced frames: frame | estimated depth | depth rendered at the estimated pose.
  outcome.mosaic_path = OutputBeside(request.out, "_mosaic.png");
  std::vector<cv::Mat3b> tiles;
  const auto add_tiles = [&](const cv::Mat3b& image, const cv::Mat1f& estimated_depth, int position) {
    tiles.push_back(image);
    tiles.push_back(ColorizeDepth(estimated_depth, z_max_mm));
    tiles.push_back(ColorizeDepth(renderer.RenderDepth(depth_camera, estimate[position].world_from_cam), z_max_mm));
  };
  if (feed) {  // the frames kept as the feed went
    const auto& kept = mosaic_frames.Items();
    auto& network = dynamic_cast<NetworkDepthSource&>(*depth);
    for (const int k : EvenlySpacedFrames(static_cast<int>(kept.size()), 6))
      add_tiles(kept[k].second, network.DepthOf(kept[k].second), kept[k].first);
  } else {
    for (const int i : EvenlySpacedFrames(n, 6)) add_tiles(frame_image(i), depth->Depth(i), i);
  }
  WriteImage(outcome.mosaic_path, TileImages(tiles, 3, std::min(depth_camera.width, 160)));
  if (!truth.empty()) {
    std::string table = EvaluateTrajectory(truth, estimate).Table();
    if (airway)
      table += GroupTable(EvaluateTrajectoryGroups(truth, estimate, GenerationGroups(*airway, truth),
                                                   GenerationGroupNames()),
                          "generation");
    LogInfo("against " + poses.string() + ":\n" + table);
  }
  return outcome;
}

}  // namespace ddvnb
