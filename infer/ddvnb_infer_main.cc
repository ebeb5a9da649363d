// ddvnb-infer: depth inference, dual-loop tracking and evaluation.
#include <ATen/Parallel.h>
#include <CLI/CLI.hpp>

#include "core/app.h"

int main(int argc, char** argv) {
  // Debian's LibTorch starts with one thread; set the budget before any tensor work.
  at::set_num_threads(ddvnb::ConfigureThreads());
  CLI::App app("Depth inference, dual-loop localisation and evaluation", "ddvnb-infer");
  app.require_subcommand(1);

  auto* depth = app.add_subcommand("depth", "Estimate depth maps (16-bit PNG) for a folder of frames");
  ddvnb::ConfigFlags depth_config;
  std::string model, depth_frames, depth_out;
  ddvnb::AddConfigFlags(depth, &depth_config);
  depth->add_option("--model", model, "Depth net checkpoint (.pt)")->required();
  depth->add_option("--frames", depth_frames, "Frames folder")->required();
  depth->add_option("--out", depth_out, "Output folder")->required();
  depth->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-infer depth", "issue #6"); });

  auto* track = app.add_subcommand("track", "Locate the bronchoscope in every frame (dual-loop tracker)");
  ddvnb::ConfigFlags track_config;
  std::string models, airway, camera, frames, init_pose, track_out, mode = "er", depth_source = "net", gt_depth,
      timestamps;
  int m = 0;
  double fps = 30.0;
  ddvnb::AddConfigFlags(track, &track_config);
  track->add_option("--models", models, "Folder of trained nets (not needed with --mode r --depth-source gt)");
  track->add_option("--airway", airway, "Airway mesh (STL, OBJ, PLY; CT frame, mm)")->required();
  track->add_option("--camera", camera, "Camera YAML")->required();
  track->add_option("--frames", frames, "Frames folder or video file")->required();
  track->add_option("--init-pose", init_pose, "TUM file whose first pose is the first frame's");
  track->add_option("--out", track_out, "Output TUM trajectory")->required();
  track->add_option("--mode", mode, "er (dual loop), e (ego-motion only), r (registration only)")
      ->check(CLI::IsMember({"er", "e", "r"}));
  track->add_option("--m", m, "Frames between registrations (default: the config's)");
  track->add_option("--depth-source", depth_source, "net or gt")->check(CLI::IsMember({"net", "gt"}));
  track->add_option("--gt-depth", gt_depth, "True depth folder (with --depth-source gt)");
  track->add_option("--timestamps", timestamps, "Frame timestamps file");
  track->add_option("--fps", fps, "Frame rate when no timestamps are given");
  track->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-infer track", "issue #6"); });

  auto* eval = app.add_subcommand("eval", "ATE, SR-5, SR-10 and rotation error of a trajectory");
  std::string gt, est, eval_out;
  eval->add_option("--gt", gt, "Ground-truth TUM trajectory")->required();
  eval->add_option("--est", est, "Estimated TUM trajectory")->required();
  eval->add_option("--out", eval_out, "JSON report");
  eval->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-infer eval", "issue #6"); });

  auto* depth_eval = app.add_subcommand("depth-eval", "MAE, RMSE, NCC, SSIM and scale drift of depth maps");
  ddvnb::ConfigFlags depth_eval_config;
  std::string gt_dir, est_dir, depth_eval_out;
  depth_eval->add_option("--gt", gt_dir, "Ground-truth depth folder")->required();
  depth_eval->add_option("--est", est_dir, "Estimated depth folder")->required();
  ddvnb::AddConfigFlags(depth_eval, &depth_eval_config, /*required=*/false);
  depth_eval->add_option("--out", depth_eval_out, "JSON report");
  depth_eval->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-infer depth-eval", "issue #6"); });

  return ddvnb::RunApp(app, argc, argv);
}
