// ddvnb-infer: depth inference, dual-loop tracking and evaluation.
#include <ATen/Parallel.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "core/app.h"
#include "core/atomic_file.h"
#include "core/csv_plot.h"
#include "core/depth_metrics.h"
#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "core/input_guard.h"
#include "core/mosaic.h"
#include "core/trajectory_metrics.h"
#include "core/progress.h"
#include "infer/ego_motion_eval.h"
#include "infer/flow_ego_motion.h"
#include "infer/sources.h"
#include "infer/start_eval.h"
#include "sim/mesh_io.h"
#include "sim/raycast_renderer.h"
#include "nets/checkpoint.h"
#include "nets/device.h"
#include "nets/net_config.h"
#include "nets/trained_models.h"
#include "core/interrupt.h"
#include "infer/track_job.h"
#include "sim/airway_tree.h"

namespace {

// --start-depth-mm of the commands that start at the trachea on their own (StartAtTrachea's start_depth_mm).
void AddStartDepthOption(CLI::App* command, double* start_depth_mm, const std::string& what) {
  command->add_option("--start-depth-mm", *start_depth_mm, what + " (-1: anywhere in the trachea)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& value) {
            const double mm = std::atof(value.c_str());
            return mm == -1 || (mm >= 0 && mm <= 1000) ? std::string() : "must be -1 or 0-1000 mm, got " + value;
          },
          "-1 or 0-1000"));
}

std::optional<double> StartDepth(double start_depth_mm) {
  return start_depth_mm < 0 ? std::nullopt : std::optional<double>(start_depth_mm);
}

}  // namespace

int main(int argc, char** argv) {
  // Debian's LibTorch starts with one thread; set the budget before any tensor work.
  at::set_num_threads(ddvnb::ConfigureThreads());
  CLI::App app("Depth inference, dual-loop localisation and evaluation", "ddvnb-infer");
  app.require_subcommand(1);

  auto* depth = app.add_subcommand("depth", "Estimate depth maps (16-bit PNG) for a frames folder or a video");
  ddvnb::ConfigFlags depth_config;
  std::string depth_models, model, depth_frames, depth_camera, depth_out;
  ddvnb::AddConfigFlags(depth, &depth_config, /*required=*/false);
  depth->add_option("--models", depth_models, "Folder of trained nets (depth.yaml + g_depth.pt); its depth.yaml is "
                                               "the config unless --config is given");
  depth->add_option("--model", model, "Depth net checkpoint (.pt), with --config, instead of --models");
  depth->add_option("--frames", depth_frames, "Frames folder or video file")->required()->check(CLI::ExistingPath);
  depth->add_option("--camera", depth_camera, "Camera YAML (default: camera.yaml beside the frames)");
  depth->add_option("--out", depth_out, "Output folder")->required();
  depth->callback([&] {
    namespace fs = std::filesystem;
    if (depth_models.empty() == model.empty())
      throw ddvnb::Error("depth: give either --models DIR or --config FILE with --model FILE");
    if (depth_config.path.empty()) {
      if (depth_models.empty()) throw ddvnb::Error("depth: --model needs --config (the net's depth.yaml)");
      depth_config.path = (fs::path(depth_models) / "depth.yaml").string();
    }
    const ddvnb::ConfigReader config = depth_config.Read();
    const int size = config.Get<int>("image_size");
    const double z_max_mm = config.Get<double>("z_max_mm");
    const torch::Device device = ddvnb::ResolveDevice(config.Get<std::string>("device", "auto"), config.source());
    ddvnb::ResnetGenerator g_depth = nullptr;
    if (!depth_models.empty()) {
      g_depth = ddvnb::LoadTrainedDepthNet(depth_models, size, z_max_mm);
    } else {
      const auto options = ddvnb::ReadResnetGeneratorOptions(config.Section("g_depth"), 3, 1);
      g_depth = ddvnb::ResnetGenerator(options);
      ddvnb::LoadNet(*g_depth, options.Describe(), model);
    }
    // The camera (undistortion, mask) of the sequence layout when there is one; else a folder's frames are used
    // as they are. A video carries no size a camera could be guessed from before decoding, so it needs one.
    const fs::path beside = fs::path(depth_frames).parent_path() / "camera.yaml";
    if (depth_camera.empty() && fs::exists(beside)) depth_camera = beside.string();
    ddvnb::Camera camera;
    if (!depth_camera.empty()) {
      camera = ddvnb::LoadCamera(depth_camera);
    } else if (fs::is_directory(depth_frames)) {
      const cv::Mat3b first = ddvnb::ReadColorImage(ddvnb::ListFrames(depth_frames).front());
      camera.width = first.cols;
      camera.height = first.rows;
      camera.fx = camera.fy = first.cols;
      camera.cx = (first.cols - 1) / 2.0;
      camera.cy = (first.rows - 1) / 2.0;
    } else {
      throw ddvnb::Error(ddvnb::Cat(depth_frames, ": a video needs --camera (no camera.yaml beside it)"));
    }
    ddvnb::CheckOutputFolder("--out", depth_out,
                             {{"--frames", depth_frames}, {"--camera", depth_camera}, {"--models", depth_models},
                              {"--model", model}, {"--config", depth_config.path}});
    ddvnb::NetworkDepthSource source(depth_frames, camera, g_depth, size, z_max_mm, device);
    // mosaic.png shows six evenly spaced frames beside their depth (its name is not a frame's, so the folder reads
    // as depth maps).
    ddvnb::WriteFolderAtomically(depth_out, "ddvnb-infer depth", [&](const std::string& folder) {
      ddvnb::ProgressBar bar("depth", source.Frames(), "frame");
      const std::vector<int> shown = ddvnb::EvenlySpacedFrames(source.Frames(), 6);
      std::vector<cv::Mat3b> tiles;
      for (int i = 0; i < source.Frames(); ++i) {
        const cv::Mat1f depth_mm = source.Depth(i);
        ddvnb::WriteDepthPng((fs::path(folder) / ddvnb::FrameName(i)).string(), depth_mm);
        if (std::find(shown.begin(), shown.end(), i) != shown.end()) {
          tiles.push_back(source.Frame(i));
          tiles.push_back(ddvnb::ColorizeDepth(depth_mm, z_max_mm));
        }
        bar.Update(i + 1);
      }
      bar.Finish();
      ddvnb::WriteImage((fs::path(folder) / "mosaic.png").string(), ddvnb::TileImages(tiles, 2, std::min(size, 160)));
      ddvnb::SaveCamera(source.DepthCamera(), (fs::path(folder) / "camera.yaml").string());
      config.SaveEffective((fs::path(folder) / "config.yaml").string());
    });
  });

  auto* track = app.add_subcommand("track", "Locate the bronchoscope in every frame (dual-loop tracker)");
  ddvnb::ConfigFlags track_config;
  std::string models, airway, camera, frames, init_pose, track_out, mode = "er", depth_source = "net", gt_depth,
      ego_motion_source, gt_poses, timestamps;
  int m = 0;
  double fps = 30.0;
  ddvnb::AddConfigFlags(track, &track_config);
  track->add_option("--models", models, "Folder of trained nets (not needed with --mode r --depth-source gt)");
  track->add_option("--airway", airway, "Airway mesh (STL, OBJ, PLY; CT frame, mm)")->required();
  track->add_option("--camera", camera, "Camera YAML")->required();
  track->add_option("--frames", frames,
                    "Frames folder or video file; or live: a V4L2 camera (/dev/video0), a camera index (0), or a "
                    "GStreamer pipeline ending in appsink")
      ->required();
  bool paced = false;
  track->add_flag("--paced", paced,
                  "Replay the frames folder or video as a live camera would deliver it (at its timestamps, the "
                  "video's own frame rate, or --fps): the tracker drops the frames it has no time for");
  track->add_option("--init-pose", init_pose, "TUM file whose first pose is the first frame's");
  double start_depth_mm = ddvnb::kDefaultStartDepthMm;
  AddStartDepthOption(track, &start_depth_mm,
                      "Without --init-pose: how far below the trachea's entry the video begins");
  track->add_option("--out", track_out, "Output TUM trajectory")->required();
  auto* mode_flag = track->add_option("--mode", mode, "er (dual loop), e (ego-motion only), r (registration only)")
      ->check(CLI::IsMember({"er", "e", "r"}));
  auto* m_flag = track->add_option("--m", m, "Frames between registrations (default: the config's)");
  track->add_option("--depth-source", depth_source, "net or gt")->check(CLI::IsMember({"net", "gt"}));
  track->add_option("--gt-depth", gt_depth, "True depth folder (with --depth-source gt)");
  track->add_option("--ego-motion-source", ego_motion_source,
                    "net (the ego-motion net), flow (the frames' texture and the reference depth), or gt: the true "
                    "relative poses of --gt-poses (an upper bound); default: the config's tracker.ego_motion")
      ->check(CLI::IsMember({"net", "gt", "flow"}));
  track->add_option("--gt-poses", gt_poses, "True TUM trajectory, one pose per frame (with --ego-motion-source gt)");
  track->add_option("--timestamps", timestamps, "Frame timestamps file");
  auto* fps_flag = track->add_option("--fps", fps, "Frame rate when no timestamps are given (default: a video's own, else 30)");
  int target_branch = -1;
  std::vector<double> target_point;
  auto* target_flag = track->add_option("--target", target_branch,
                                        "Navigate to this branch's end: _frames.csv gains to_target_mm, next_branch");
  track->add_option("--target-point", target_point, "Navigate to the centreline nearest to X,Y,Z (mm)")
      ->delimiter(',')
      ->expected(3)
      ->excludes(target_flag);
  std::string igtl, igtl_device = "BronchoscopeToCT";
  bool igtl_frames = false, igtl_status = false;
  auto* igtl_flag = track->add_option("--igtl", igtl,
                                      "Stream every pose as it is computed to an OpenIGTLink server at HOST:PORT "
                                      "(3D Slicer's OpenIGTLinkIF listens on 18944)");
  track->add_option("--igtl-device", igtl_device, "Device name of the TRANSFORM messages (world_from_cam, mm)")
      ->needs(igtl_flag);
  track->add_flag("--igtl-frames", igtl_frames, "Also send each frame as an IMAGE message (device Bronchoscope)")
      ->needs(igtl_flag);
  track->add_flag("--igtl-status", igtl_status,
                  "Also send a STRING message (device Navigation): the branch, its lobe, the distance from the carina "
                  "and, with --target, to the target and the next branch")
      ->needs(igtl_flag);
  track->callback([&] {
    ddvnb::TrackRequest request;
    request.config_path = track_config.path;
    request.overrides = track_config.overrides;
    request.models_dir = models;
    request.airway = airway;
    request.camera = camera;
    request.frames = frames;
    request.init_pose = init_pose;
    request.start_depth_mm = StartDepth(start_depth_mm);
    request.out = track_out;
    request.mode = *mode_flag ? mode : "";
    if (*m_flag) request.m = m;
    request.depth_source = depth_source;
    request.gt_depth = gt_depth;
    request.ego_motion_source = ego_motion_source;
    request.gt_poses = gt_poses;
    request.timestamps = timestamps;
    if (*fps_flag) request.fps = fps;
    request.paced = paced;
    if (*target_flag) request.target_branch = target_branch;
    if (!target_point.empty()) request.target_point_mm = Eigen::Vector3d(target_point[0], target_point[1], target_point[2]);
    request.igtl = igtl;
    request.igtl_device = igtl_device;
    request.igtl_frames = igtl_frames;
    request.igtl_status = igtl_status;
    const ddvnb::TrackOutcome outcome = ddvnb::RunTrackJob(request);
    std::cout << outcome.summary.BriefReport() << "\n" << outcome.EndToEndReport() << "\n" << outcome.latency_report
              << "\n";
    if (!outcome.igtl_report.empty()) std::cout << outcome.igtl_report << "\n";
    std::cout << "wrote " << track_out << ", " << outcome.csv_path << ", " << outcome.plot_path << ", "
              << outcome.mosaic_path << ", " << outcome.markups_path << "\n";
    if (outcome.interrupted)
      throw ddvnb::InterruptedError(ddvnb::Cat("interrupted: ", track_out, " and the files beside it hold the ",
                                               outcome.summary.frames.size(), " frames tracked before it"));
  });

  auto* eval = app.add_subcommand("eval", "ATE, SR-5, SR-10 and rotation error of a trajectory");
  std::string gt, est, eval_out;
  eval->add_option("--gt", gt, "Ground-truth TUM trajectory")->required();
  eval->add_option("--est", est, "Estimated TUM trajectory")->required();
  eval->add_option("--out", eval_out, "JSON report");
  ddvnb::TrajectoryEvalOptions eval_options;
  eval->add_option("--rpe-frames", eval_options.rpe_frames, "Frame gap of the relative pose error");
  std::string eval_centerline;
  eval->add_option("--centerline", eval_centerline,
                   "The airway's centerline.yaml: the metrics also by generation (trachea, 1-2, 3-4, 5+)");
  eval->callback([&] {
    if (!eval_out.empty())
      ddvnb::CheckOutputFile("--out", eval_out, {{"--gt", gt}, {"--est", est}, {"--centerline", eval_centerline}});
    const ddvnb::Trajectory truth = ddvnb::ReadTumTrajectory(gt), estimate = ddvnb::ReadTumTrajectory(est);
    const ddvnb::TrajectoryMetrics metrics = ddvnb::EvaluateTrajectory(truth, estimate, eval_options);
    std::cout << metrics.Table();
    std::vector<ddvnb::GroupMetrics> by_generation;
    if (!eval_centerline.empty()) {
      by_generation = ddvnb::EvaluateTrajectoryGroups(
          truth, estimate, ddvnb::GenerationGroups(ddvnb::LoadCenterline(eval_centerline), truth),
          ddvnb::GenerationGroupNames(), eval_options);
      std::cout << ddvnb::GroupTable(by_generation, "generation");
    }
    if (!eval_out.empty()) ddvnb::WriteFileAtomically(eval_out, metrics.Json(by_generation));
  });

  auto* ego_eval = app.add_subcommand("ego-eval", "How well the flow ego-motion of a track config follows a simulated "
                                                 "sequence, from the true pose at every loop's reference");
  ddvnb::ConfigFlags ego_eval_config;
  std::string ego_airway, ego_camera, ego_frames, ego_gt, ego_out;
  ddvnb::AddConfigFlags(ego_eval, &ego_eval_config);
  ego_eval->add_option("--airway", ego_airway, "Airway mesh the sequence was rendered in (its depth at the true "
                                               "reference poses is the flow's)")->required();
  ego_eval->add_option("--camera", ego_camera, "Camera YAML")->required();
  ego_eval->add_option("--frames", ego_frames, "Frames folder or video file")->required()->check(CLI::ExistingPath);
  ego_eval->add_option("--gt", ego_gt, "True poses (TUM), one a frame")->required();
  ego_eval->add_option("--out", ego_out, "JSON report");
  ego_eval->callback([&] {
    if (!ego_out.empty())
      ddvnb::CheckOutputFile("--out", ego_out, {{"--config", ego_eval_config.path}, {"--airway", ego_airway},
                                                {"--camera", ego_camera}, {"--frames", ego_frames}, {"--gt", ego_gt}});
    const ddvnb::ConfigReader config = ego_eval_config.Read();
    const int image_size = config.Get<int>("image_size");
    const ddvnb::ConfigReader tracker = config.Section("tracker");
    const ddvnb::TrackerOptions tracker_options = ddvnb::ReadTrackerOptions(tracker);
    const ddvnb::FlowEgoMotionOptions flow_options = ddvnb::ReadFlowEgoMotionOptions(tracker);
    // The rest of the config is the tracker's, not read here.
    if (tracker.Has("flow")) tracker.Section("flow").CheckNoUnknownKeys();
    const ddvnb::Camera lens = ddvnb::LoadCamera(ego_camera);
    const ddvnb::Trajectory truth = ddvnb::ReadTumTrajectory(ego_gt);
    const ddvnb::FramePreparer preparer(lens, image_size);
    std::vector<cv::Mat3b> prepared = ddvnb::LoadPreparedFrames(ego_frames, preparer);
    if (prepared.size() != truth.size())
      throw ddvnb::Error(ddvnb::Cat(ego_frames, ": ", prepared.size(), " frames but ", ego_gt, " has ", truth.size(),
                                    " poses"));
    const ddvnb::RaycastRenderer renderer(ddvnb::LoadMesh(ego_airway));
    const int frame_count = int(prepared.size());
    // Without the net as its fallback: a frame without texture goes on at the loop's rate (else the identity).
    ddvnb::FlowEgoMotion flow(std::move(prepared), preparer.SquareCamera(), preparer.SquareMask(), flow_options);
    ddvnb::NoDepthSource no_depth(frame_count, preparer.SquareCamera());
    ddvnb::ProgressBar bar("ego-eval", (frame_count - 1) / tracker_options.m, "loop");
    const ddvnb::EgoMotionEvalSummary summary =
        ddvnb::EvaluateEgoMotion(flow, no_depth, truth, frame_count, renderer, preparer.SquareCamera(),
                                 tracker_options.m, [&](int done, int) { bar.Update(done); });
    bar.Finish();
    std::cout << summary.BriefReport() << "\n" << flow.Stats().BriefReport() << "\n";
    if (!ego_out.empty()) ddvnb::WriteFileAtomically(ego_out, summary.Json());
  });

  auto* start_eval = app.add_subcommand("start-eval", "How well the tracker's automatic start finds the scope: "
                                                     "every frame started from on its own (ddvnb-sim path --starts)");
  ddvnb::ConfigFlags start_eval_config;
  std::string start_models, start_airway, start_camera, start_frames, start_gt, start_true_depth, start_out;
  double start_eval_depth_mm = ddvnb::kDefaultStartDepthMm;
  ddvnb::AddConfigFlags(start_eval, &start_eval_config);
  auto* start_models_flag =
      start_eval->add_option("--models", start_models, "Folder of trained nets (depth.yaml + g_depth.pt)");
  start_eval->add_option("--gt-depth", start_true_depth, "Instead of --models: the frames' true depth (the search "
                                                         "apart from the depth net)")
      ->excludes(start_models_flag)
      ->check(CLI::ExistingDirectory);
  start_eval->add_option("--airway", start_airway, "Airway mesh, its centerline.yaml beside it")->required();
  start_eval->add_option("--camera", start_camera, "Camera YAML")->required();
  start_eval->add_option("--frames", start_frames, "Frames folder or video file, a start each")
      ->required()
      ->check(CLI::ExistingPath);
  start_eval->add_option("--gt", start_gt, "True poses (TUM), one a frame")->required();
  AddStartDepthOption(start_eval, &start_eval_depth_mm, "How far below the trachea's entry the starts are expected");
  start_eval->add_option("--out", start_out, "JSON report (each start's errors and time)");
  start_eval->callback([&] {
    namespace fs = std::filesystem;
    const std::string centerline = (fs::path(start_airway).parent_path() / "centerline.yaml").string();
    if (!start_out.empty())
      ddvnb::CheckOutputFile("--out", start_out, {{"--config", start_eval_config.path}, {"--airway", start_airway},
                                                  {"--camera", start_camera}, {"--frames", start_frames},
                                                  {"--gt", start_gt}});
    const ddvnb::ConfigReader config = start_eval_config.Read();
    const int image_size = config.Get<int>("image_size");
    const double z_max_mm = config.Get<double>("z_max_mm");
    const torch::Device device = ddvnb::ResolveDevice(config.Get<std::string>("device", "auto"), config.source());
    ddvnb::TrackerOptions options = ddvnb::ReadTrackerOptions(config.Section("tracker"));
    ddvnb::FitTrackerOptionsToRun(&options, z_max_mm, start_eval_config.path);
    const ddvnb::Camera lens = ddvnb::LoadCamera(start_camera);
    const ddvnb::Trajectory truth = ddvnb::ReadTumTrajectory(start_gt);
    const ddvnb::AirwayTree tree = ddvnb::LoadCenterline(centerline);
    const ddvnb::RaycastRenderer renderer(ddvnb::LoadMesh(start_airway));
    if (start_models.empty() == start_true_depth.empty())
      throw ddvnb::Error("start-eval: give --models DIR (the depth net) or --gt-depth DIR (the frames' true depth)");
    const ddvnb::FramePreparer preparer(lens, image_size);
    const auto frames =
        std::make_shared<const ddvnb::RecordedFrames>(ddvnb::LoadPreparedFrames(start_frames, preparer));
    std::unique_ptr<ddvnb::DepthSource> depth;
    if (start_true_depth.empty())
      depth = std::make_unique<ddvnb::NetworkDepthSource>(
          frames, lens, ddvnb::LoadTrainedDepthNet(start_models, image_size, z_max_mm), image_size, z_max_mm, device);
    else
      depth = std::make_unique<ddvnb::GroundTruthDepthSource>(start_true_depth, lens, image_size);
    if (frames->Count() != int(truth.size()))
      throw ddvnb::Error(ddvnb::Cat(start_frames, ": ", frames->Count(), " frames but ", start_gt, " has ",
                                    truth.size(), " poses"));
    if (depth->Frames() != int(truth.size()))
      throw ddvnb::Error(ddvnb::Cat(start_true_depth.empty() ? start_frames : start_true_depth, ": ", depth->Frames(),
                                    " frames but ", start_gt, " has ", truth.size(), " poses"));
    ddvnb::ProgressBar bar("start-eval", depth->Frames(), "start");
    const ddvnb::StartEvalSummary summary =
        ddvnb::EvaluateStarts(*depth, *frames, truth, tree, renderer, preparer.SquareMask(), options,
                              StartDepth(start_eval_depth_mm), [&](int done, int) { bar.Update(done); });
    bar.Finish();
    std::cout << summary.BriefReport() << "\n";
    if (!start_out.empty()) ddvnb::WriteFileAtomically(start_out, summary.Json());
  });

  auto* plot = app.add_subcommand("plot", "Columns of a CSV table as curves (PNG): a panel per --y, a series per "
                                         "--group value");
  std::string plot_csv, plot_out;
  ddvnb::CsvPlotOptions plot_options;
  plot->add_option("--csv", plot_csv, "CSV with a header row")->required();
  plot->add_option("--x", plot_options.x, "The x column")->required();
  plot->add_option("--y", plot_options.y, "A y column (repeat for more panels)")->required();
  plot->add_option("--group", plot_options.group, "A column whose values make the series");
  plot->add_option("--x-label", plot_options.x_label, "The x axis' label (default: the x column)");
  plot->add_option("--out", plot_out, "PNG to write")->required();
  plot->callback([&] {
    ddvnb::CheckOutputFile("--out", plot_out, {{"--csv", plot_csv}});
    ddvnb::WriteImage(plot_out, ddvnb::PlotCsv(plot_csv, plot_options));
  });

  auto* depth_eval = app.add_subcommand("depth-eval", "MAE, RMSE, NCC, SSIM and scale drift of depth maps, and the "
                                                     "error by range of true depth");
  ddvnb::ConfigFlags depth_eval_config;
  std::string gt_dir, est_dir, depth_eval_out, depth_eval_camera;
  std::vector<double> range_edges_mm;
  depth_eval->add_option("--gt", gt_dir, "Ground-truth depth folder")->required();
  depth_eval->add_option("--est", est_dir, "Estimated depth folder")->required();
  ddvnb::AddConfigFlags(depth_eval, &depth_eval_config, /*required=*/false);
  depth_eval->add_option("--out", depth_eval_out, "JSON report");
  depth_eval->add_option("--camera", depth_eval_camera,
                         "Camera YAML whose scope mask bounds the scored pixels (default: camera.yaml beside --gt)");
  depth_eval->add_option("--range-edges", range_edges_mm,
                         "Increasing true-depth edges (mm) of the error breakdown (default: 0 10 20 40 80 z_max)");
  depth_eval->callback([&] {
    const auto mosaic_of = [](const std::string& json) {
      return std::filesystem::path(json).replace_extension("").string() + "_mosaic.png";
    };
    if (!depth_eval_out.empty()) {
      const std::vector<ddvnb::CommandInput> inputs = {
          {"--gt", gt_dir}, {"--est", est_dir}, {"--config", depth_eval_config.path}, {"--camera", depth_eval_camera}};
      ddvnb::CheckOutputFile("--out", depth_eval_out, inputs);
      ddvnb::CheckOutputFile("--out's _mosaic.png", mosaic_of(depth_eval_out), inputs);
    }
    double z_max_mm = 150;
    if (!depth_eval_config.path.empty()) {
      const ddvnb::ConfigReader config = depth_eval_config.Read();
      z_max_mm = config.Get<double>("z_max_mm");
    }
    if (range_edges_mm.empty()) range_edges_mm = ddvnb::DefaultDepthRangeEdges(z_max_mm);
    // Only pixels inside the scope's image are scored: the mask of the sequence's camera, when it has one.
    const std::filesystem::path beside = std::filesystem::path(gt_dir).parent_path() / "camera.yaml";
    if (depth_eval_camera.empty() && std::filesystem::exists(beside)) depth_eval_camera = beside.string();
    cv::Mat1b scope_mask;
    std::optional<ddvnb::Camera> gt_camera;
    if (!depth_eval_camera.empty()) {
      gt_camera = ddvnb::LoadCamera(depth_eval_camera);
      if (!gt_camera->mask_path.empty()) scope_mask = ddvnb::ReadMask(gt_camera->mask_path);
    }
    std::optional<ddvnb::FramePreparer> to_net_input;  // the truth on the estimate's pixels, made once
    const std::vector<std::string> gt_files = ddvnb::ListFrames(gt_dir), est_files = ddvnb::ListFrames(est_dir);
    if (gt_files.size() != est_files.size())
      throw ddvnb::Error(ddvnb::Cat(est_dir, ": ", est_files.size(), " depth maps but ", gt_dir, " has ", gt_files.size()));
    std::vector<ddvnb::DepthFrameMetrics> frames;
    const std::vector<int> shown = ddvnb::EvenlySpacedFrames(int(gt_files.size()), 6);
    std::vector<cv::Mat3b> tiles;  // estimate | truth | |error| of the shown frames
    for (size_t i = 0; i < gt_files.size(); ++i) {
      cv::Mat1f gt_depth = ddvnb::ReadDepthPng(gt_files[i]), est_depth = ddvnb::ReadDepthPng(est_files[i]);
      if (!scope_mask.empty() && scope_mask.size() != gt_depth.size())
        throw ddvnb::Error(ddvnb::Cat(depth_eval_camera, ": its mask is ", scope_mask.cols, "x", scope_mask.rows,
                                      " but ", gt_files[i], " is ", gt_depth.cols, "x", gt_depth.rows));
      cv::Mat1b mask = scope_mask;
      if (est_depth.size() != gt_depth.size()) {  // estimates at the net's size: compare on the centred square
        if (est_depth.rows != est_depth.cols)
          throw ddvnb::Error(ddvnb::Cat(est_files[i], ": estimate is ", est_depth.cols, "x", est_depth.rows,
                                        ", neither the truth's size nor a square net input"));
        if (gt_camera) {  // undistorted too, as the frames the estimate came from were (and the mask with them)
          if (!to_net_input || to_net_input->SquareCamera().width != est_depth.cols)
            to_net_input.emplace(*gt_camera, est_depth.cols);
          gt_depth = to_net_input->PrepareDepth(gt_depth, gt_files[i]);
          mask = to_net_input->SquareMask();
        } else {
          gt_depth = ddvnb::CenterSquareResize(gt_depth, est_depth.cols, cv::INTER_NEAREST);
        }
      }
      frames.push_back(ddvnb::EvaluateDepthFrame(gt_depth, est_depth, z_max_mm, mask, range_edges_mm));
      if (std::find(shown.begin(), shown.end(), int(i)) != shown.end())
        tiles.insert(tiles.end(), {ddvnb::ColorizeDepth(est_depth, z_max_mm), ddvnb::ColorizeDepth(gt_depth, z_max_mm),
                                   ddvnb::ColorizeDepthError(est_depth, gt_depth, z_max_mm)});
    }
    const ddvnb::DepthMetrics metrics = ddvnb::SummarizeDepth(frames);
    std::cout << metrics.Table();
    if (!depth_eval_out.empty()) {
      ddvnb::WriteFileAtomically(depth_eval_out, metrics.Json());
      ddvnb::WriteImage(mosaic_of(depth_eval_out), ddvnb::TileImages(tiles, 3, std::min(tiles.front().cols, 160)));
    }
  });

  return ddvnb::RunApp(app, argc, argv);
}
