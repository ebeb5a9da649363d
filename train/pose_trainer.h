#pragma once
// `ddvnb-train pose`: the ego-motion net on depth pairs (z_a, z_b), b - a drawn from [-g, g] \ {0}, target
// a_from_b as the 6-vector of DESIGN.md, Adam, the paper's loss ||T - T^|| + w ||r - r^||. The depth maps are the
// true ones (the paper) or, given a depth net, that net's depth of the rgb/ frames: what the tracker will feed it.
// The last sequences of the dataset are held out for validation (mean translation and rotation error between
// frames 5 apart). Every epoch writes an atomic checkpoint (net, optimiser, epoch, config); --resume continues
// from it bit-identically, and a larger train.epochs extends a finished run.
#include <string>
#include <vector>

#include "core/config.h"
#include "nets/pose_net.h"
#include "train/distributed.h"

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
  bool validated = false;  // false when no sequence was held out: the val_ fields mean nothing then
};

struct PoseTrainSummary {
  std::vector<PoseEpochReport> epochs;
  std::string BriefReport() const;
};

struct PoseTrainRequest {
  std::string data_root;      // ddvnb-sim dataset: poses.txt with depth/ (or rgb/ with a depth net)
  std::string depth_net_dir;  // optional: depth.yaml + g_depth.pt; train on its depth of rgb/ instead of depth/
  std::string out_dir;
  bool resume = false;
  int threads = 1;            // for decoding frames
  // Data-parallel across processes (train/distributed.h): train.batch_size is each rank's; rank 0 writes.
  DistributedOptions distributed;
};

// Writes OUT/pose_net.pt (the net, as the tracker loads it), OUT/pose.yaml (the effective config),
// OUT/checkpoint.pt, OUT/training_data.yaml, OUT/train_log.csv and OUT/train_log.png (learning curves).
PoseTrainSummary TrainPoseNet(const ConfigReader& config, const PoseTrainRequest& request);

}  // namespace ddvnb
