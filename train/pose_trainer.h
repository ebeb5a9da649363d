#pragma once
// `ddvnb-train pose`: the ego-motion net on virtual depth pairs (z_a, z_b), b - a drawn from [-g, g] \ {0}, target
// a_from_b as the 6-vector of DESIGN.md, Adam, the paper's loss ||T - T^|| + w ||r - r^||. The last sequences of
// the dataset are held out for validation (mean translation and rotation error between frames 5 apart). Every
// epoch writes an atomic checkpoint (net, optimiser, epoch, config); --resume continues from it bit-identically,
// and a larger train.epochs extends a finished run.
#include <string>
#include <vector>

#include "core/config.h"
#include "nets/pose_net.h"

namespace ddvnb {

struct PoseTrainOptions {
  int image_size = 128;
  double z_max_mm = 150;
  std::string device = "auto";
  PoseNetOptions net;
  int epochs = 20;
  double lr = 2e-4;
  double lr_decay = 1.0;            // lr x lr_decay^epoch: settles the norm loss, which Adam otherwise rattles in
  int batch_size = 8;
  int seed = 1;
  int max_frame_gap = 10;
  double rotation_weight = 100;
  int pairs_per_epoch = 0;          // 0: one pair per training frame
  double validation_fraction = 0.2; // of the sequences, taken from the end (at least one when there are two)
  void Check(const std::string& context = "pose config") const;
};

PoseTrainOptions ReadPoseTrainOptions(const ConfigReader& config);

struct PoseEpochReport {
  int epoch = 0;
  int64_t step = 0;
  double loss = 0, val_translation_mm = 0, val_rotation_deg = 0, seconds = 0;
};

struct PoseTrainSummary {
  std::vector<PoseEpochReport> epochs;
  std::string BriefReport() const;
};

// Writes OUT/pose_net.pt (the net, as the tracker loads it), OUT/pose.yaml (the effective config),
// OUT/checkpoint.pt, OUT/train_log.csv and OUT/train_log.png (learning curves).
PoseTrainSummary TrainPoseNet(const ConfigReader& config, const std::string& data_root, const std::string& out_dir,
                              bool resume);

}  // namespace ddvnb
