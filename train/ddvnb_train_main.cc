// ddvnb-train: the ego-motion (pose) net and the CycleGAN-style depth net.
#include <ATen/Parallel.h>
#include <CLI/CLI.hpp>

#include <iostream>

#include "core/app.h"
#include "core/input_guard.h"
#include "train/depth_trainer.h"
#include "train/pose_trainer.h"

namespace {

// Both trainers are data-parallel over the ranks the launch's environment describes.
void AddDistributedFlags(CLI::App* command, std::string* backend, double* timeout_s) {
  command->add_option("--dist-backend", *backend,
                      "Data-parallel over the ranks that RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, MASTER_PORT "
                      "describe (torchrun's variables; scripts/train-dist.sh): gloo or nccl (default: nccl on CUDA, "
                      "else gloo)")
      ->check(CLI::IsMember({"gloo", "nccl"}));
  command->add_option("--dist-timeout", *timeout_s, "Seconds a rank waits for the others before it stops");
}

}  // namespace

int main(int argc, char** argv) {
  // Debian's LibTorch starts with one thread; set the budget before any tensor work.
  at::set_num_threads(ddvnb::ConfigureThreads());
  CLI::App app("Train the DD-VNB networks", "ddvnb-train");
  app.require_subcommand(1);

  auto* pose = app.add_subcommand("pose", "Train the FlowNetC-based ego-motion net on virtual depth pairs");
  ddvnb::ConfigFlags pose_config;
  ddvnb::PoseTrainRequest pose_request;
  ddvnb::AddConfigFlags(pose, &pose_config);
  pose->add_option("--data", pose_request.data_root, "Virtual dataset root (ddvnb-sim dataset)")->required();
  pose->add_option("--depth-net", pose_request.depth_net_dir,
                   "Train on this depth net's depth of the rgb/ frames (folder with depth.yaml + g_depth.pt) instead "
                   "of the true depth/: the depth the tracker will feed the net");
  pose->add_option("--out", pose_request.out_dir, "Output folder (checkpoints, logs)")->required();
  pose->add_flag("--resume", pose_request.resume, "Continue from the last checkpoint in --out");
  std::string dist_backend;
  double dist_timeout_s = 300;
  AddDistributedFlags(pose, &dist_backend, &dist_timeout_s);
  pose->callback([&] {
    ddvnb::CheckOutputFile("--out", pose_request.out_dir,
                           {{"--data", pose_request.data_root}, {"--depth-net", pose_request.depth_net_dir},
                            {"--config", pose_config.path}});
    pose_request.threads = at::get_num_threads();
    pose_request.distributed = ddvnb::DistributedFromEnvironment(dist_backend, dist_timeout_s);
    std::cout << ddvnb::TrainPoseNet(pose_config.Read(), pose_request).BriefReport() << "\n";
  });

  auto* depth = app.add_subcommand("depth", "Train the depth net with view- and geometry-consistency losses");
  ddvnb::ConfigFlags depth_config;
  ddvnb::DepthTrainRequest request;
  ddvnb::AddConfigFlags(depth, &depth_config);
  depth->add_option("--real", request.real_root, "Real-domain frames (sequence layout; depth and poses never read)")
      ->required();
  depth->add_option("--virtual", request.virtual_root, "Virtual dataset root (ddvnb-sim dataset: depth/)")->required();
  depth->add_option("--pose-net", request.pose_net_dir,
                    "Trained ego-motion net: folder with pose.yaml + pose_net.pt (needed unless tau1 = tau2 = eta = 0)");
  depth->add_option("--validation", request.validation_root,
                    "Held-out real-style sequences with true depth/, scored every epoch");
  depth->add_option("--out", request.out_dir, "Output folder (checkpoints, logs, mosaics)")->required();
  depth->add_flag("--resume", request.resume, "Continue from the last checkpoint in --out");
  AddDistributedFlags(depth, &dist_backend, &dist_timeout_s);
  depth->callback([&] {
    ddvnb::CheckOutputFile("--out", request.out_dir,
                           {{"--real", request.real_root}, {"--virtual", request.virtual_root},
                            {"--pose-net", request.pose_net_dir}, {"--validation", request.validation_root},
                            {"--config", depth_config.path}});
    request.threads = at::get_num_threads();
    request.distributed = ddvnb::DistributedFromEnvironment(dist_backend, dist_timeout_s);
    std::cout << ddvnb::TrainDepthNet(depth_config.Read(), request).BriefReport() << "\n";
  });

  return ddvnb::RunApp(app, argc, argv);
}
