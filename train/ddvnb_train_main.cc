// ddvnb-train: the ego-motion (pose) net and the CycleGAN-style depth net.
#include <ATen/Parallel.h>
#include <CLI/CLI.hpp>

#include <iostream>

#include "core/app.h"
#include "train/pose_trainer.h"

int main(int argc, char** argv) {
  // Debian's LibTorch starts with one thread; set the budget before any tensor work.
  at::set_num_threads(ddvnb::ConfigureThreads());
  CLI::App app("Train the DD-VNB networks", "ddvnb-train");
  app.require_subcommand(1);

  auto* pose = app.add_subcommand("pose", "Train the FlowNetC-based ego-motion net on virtual depth pairs");
  ddvnb::ConfigFlags pose_config;
  std::string pose_data, pose_out;
  bool pose_resume = false;
  ddvnb::AddConfigFlags(pose, &pose_config);
  pose->add_option("--data", pose_data, "Virtual dataset root (ddvnb-sim dataset)")->required();
  pose->add_option("--out", pose_out, "Output folder (checkpoints, logs)")->required();
  pose->add_flag("--resume", pose_resume, "Continue from the last checkpoint in --out");
  pose->callback([&] {
    std::cout << ddvnb::TrainPoseNet(pose_config.Read(), pose_data, pose_out, pose_resume).BriefReport() << "\n";
  });

  auto* depth = app.add_subcommand("depth", "Train the depth net with view- and geometry-consistency losses");
  ddvnb::ConfigFlags depth_config;
  std::string real, virtual_data, pose_net, depth_out;
  bool depth_resume = false;
  ddvnb::AddConfigFlags(depth, &depth_config);
  depth->add_option("--real", real, "Real-domain frames (sequence layout; depth and poses never read)")->required();
  depth->add_option("--virtual", virtual_data, "Virtual dataset root (depth + poses)")->required();
  depth->add_option("--pose-net", pose_net, "Trained ego-motion net checkpoint (.pt)")->required();
  depth->add_option("--out", depth_out, "Output folder (checkpoints, logs)")->required();
  depth->add_flag("--resume", depth_resume, "Continue from the last checkpoint in --out");
  depth->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-train depth", "issue #5"); });

  return ddvnb::RunApp(app, argc, argv);
}
