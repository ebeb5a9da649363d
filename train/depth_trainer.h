#pragma once
// `ddvnb-train depth`: DD-VNB's CycleGAN-style depth net (paper III.A, IV.B). G_depth: frames -> depth and
// G_image: depth -> frames with LSGAN discriminators D_depth, D_image, cycle and identity terms, and, after the
// warm-up epochs, the view-consistency losses L_rec_xhat (generated frames) and L_rec_x (real frames) and the
// geometry-consistency loss L_gc on pairs (x_(t-n), x_t) of one real sequence, warped with P^ from the frozen,
// trained ego-motion net: L = beta L_cyc + gamma L_iden + delta L_adv + tau1 L_rec_xhat + tau2 L_rec_x + eta L_gc.
// The cyclegan baseline and the ablations are configs (weights 0), not code paths.
//
// Real frames are unpaired: only their rgb/ and camera.yaml are read. Virtual depth maps come from a simulator
// dataset. A held-out set with known depth (optional) is scored every epoch: SSIM, NCC, MAE, RMSE, scale drift.
#include <string>
#include <vector>

#include "core/config.h"
#include "train/distributed.h"
#include "core/depth_metrics.h"
#include "nets/patch_discriminator.h"
#include "nets/resnet_generator.h"

namespace ddvnb {

struct DepthLossWeights {
  double beta = 10, gamma = 5, delta = 1;  // cycle, identity (absolute), adversarial
  double tau1 = 0.3, tau2 = 5, eta = 5;    // L_rec_xhat, L_rec_x, L_gc after the warm-up
  int warmup_epochs = 10;                  // tau1 = tau2 = eta = 0 before
  bool pose_gradients = false;             // false: P^ detached; the pose net is frozen either way
  // L_rec_x^ warps virtual pairs with their true poses; only the real pair's terms need the ego-motion net.
  bool NeedsPoseNet() const { return tau2 > 0 || eta > 0; }
};

struct DepthTrainOptions {
  int image_size = 128;
  double z_max_mm = 150;
  std::string device = "auto";
  ResnetGeneratorOptions g_depth, g_image;
  PatchDiscriminatorOptions d_depth, d_image;
  DepthLossWeights losses;
  int epochs = 30;
  double lr = 1e-4, beta1 = 0.5, beta2 = 0.999;
  int decay_epochs = 0;      // the last ones, lr falling linearly towards 0 (CycleGAN); 0 = constant (paper)
  int batch_size = 1;        // pairs per step (2 x batch_size real frames)
  int seed = 1;
  int max_frame_gap = 5;     // n in [1, g]
  int image_pool = 50;
  int pairs_per_epoch = 0;   // 0: one pair per real frame
  int validation_frames = 64;
  // > 0: G_depth's weights are also averaged over the steps (exponential moving average with this decay per
  // step); validation, the mosaics, g_depth.pt and g_depth_best.pt are the average. 0 = off (the paper).
  double ema_decay = 0;
  // Also keep every epoch's G_depth (as g_depth.pt is then) in OUT/epochs/g_depth_NNN.pt, for choosing an epoch by
  // another measure than the validation RMSE (e.g. tracking the validation airway).
  bool keep_epoch_weights = false;
  void Check(const std::string& context = "depth config") const;
};

DepthTrainOptions ReadDepthTrainOptions(const ConfigReader& config);

struct DepthEpochReport {
  int epoch = 0;
  int64_t step = 0;
  // Means over the epoch's steps; rec/gc terms are unweighted and 0 during the warm-up.
  double generator = 0, adversarial = 0, cycle = 0, identity = 0, rec_xhat = 0, rec_x = 0, gc = 0;
  double d_depth = 0, d_image = 0;
  bool validated = false;
  DepthMetrics validation;
  double seconds = 0;
};

struct DepthTrainSummary {
  std::vector<DepthEpochReport> epochs;
  std::string BriefReport() const;
};

struct DepthTrainRequest {
  std::string real_root;        // sequences with rgb/ + camera.yaml
  std::string virtual_root;     // ddvnb-sim dataset (depth/)
  std::string pose_net_dir;     // pose.yaml + pose_net.pt; needed when a consistency weight is > 0
  std::string validation_root;  // optional: sequences with rgb/, depth/, camera.yaml
  std::string out_dir;
  bool resume = false;
  int threads = 1;              // for decoding
  // Data-parallel across processes (train/distributed.h): train.batch_size is each rank's; rank 0 writes.
  DistributedOptions distributed;
};

// Writes OUT/g_depth.pt (as the tracker loads it, with OUT/depth.yaml; with train.ema_decay the weight average,
// and the weights being trained in g_depth_training.pt), g_depth_best.pt (the epoch of lowest validation RMSE,
// when there is a validation set), epochs/g_depth_NNN.pt (with train.keep_epoch_weights), g_image.pt, d_depth.pt,
// d_image.pt, checkpoint.pt (optimisers, pools, counters), train_log.csv, train_log.png (learning curves) and
// mosaics/epoch_NNN.png, all atomically.
DepthTrainSummary TrainDepthNet(const ConfigReader& config, const DepthTrainRequest& request);

}  // namespace ddvnb
