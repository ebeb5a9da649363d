#include "train/depth_trainer.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/curve_plot.h"
#include "core/folder_lock.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/mosaic.h"
#include "core/progress.h"
#include "losses/consistency_losses.h"
#include "losses/gan_losses.h"
#include "losses/image_pool.h"
#include "losses/inverse_warp.h"
#include "losses/pose_conversion.h"
#include "nets/checkpoint.h"
#include "nets/depth_encoding.h"
#include "nets/depth_prediction.h"
#include "nets/device.h"
#include "nets/net_config.h"
#include "nets/tensor_image.h"
#include "nets/trained_models.h"
#include "nets/weight_average.h"
#include "train/depth_sequences.h"
#include "train/frame_pairs.h"
#include "train/frame_sequences.h"
#include "train/training_data.h"
#include "train/training_log.h"

namespace ddvnb {
namespace fs = std::filesystem;

void DepthTrainOptions::Check(const std::string& context) const {
  CheckOption(image_size >= 64 && image_size % 64 == 0, context, "image_size", "must be a multiple of 64", image_size);
  CheckOption(z_max_mm > 0 && z_max_mm < 655.35, context, "z_max_mm", "must be in (0, 655.35)", z_max_mm);
  for (const auto& [name, value] : {std::pair{"losses.beta", losses.beta}, {"losses.gamma", losses.gamma},
                                    {"losses.delta", losses.delta}, {"losses.tau1", losses.tau1},
                                    {"losses.tau2", losses.tau2}, {"losses.eta", losses.eta}})
    CheckOption(value >= 0, context, name, "must be >= 0", value);
  CheckOption(losses.warmup_epochs >= 0, context, "losses.warmup_epochs", "must be >= 0", losses.warmup_epochs);
  CheckOption(epochs >= 1, context, "train.epochs", "must be >= 1", epochs);
  CheckOption(lr > 0, context, "train.lr", "must be > 0", lr);
  CheckOption(decay_epochs >= 0, context, "train.decay_epochs", "must be >= 0", decay_epochs);
  CheckOption(beta1 >= 0 && beta1 < 1 && beta2 >= 0 && beta2 < 1, context, "train.betas", "must be in [0, 1)", beta1);
  CheckOption(batch_size >= 1, context, "train.batch_size", "must be >= 1", batch_size);
  CheckOption(max_frame_gap >= 1, context, "train.max_frame_gap", "must be >= 1", max_frame_gap);
  CheckOption(image_pool >= 0, context, "train.image_pool", "must be >= 0", image_pool);
  CheckOption(pairs_per_epoch >= 0, context, "train.pairs_per_epoch", "must be >= 0", pairs_per_epoch);
  CheckOption(validation_frames >= 1, context, "train.validation_frames", "must be >= 1", validation_frames);
  CheckOption(ema_decay >= 0 && ema_decay < 1, context, "train.ema_decay", "must be in [0, 1)", ema_decay);
}

DepthTrainOptions ReadDepthTrainOptions(const ConfigReader& config) {
  DepthTrainOptions o;
  config.Get<std::string>("profile", "");
  o.image_size = config.Get<int>("image_size");
  o.z_max_mm = config.Get<double>("z_max_mm");
  o.device = config.Get<std::string>("device", o.device);
  o.g_depth = ReadResnetGeneratorOptions(config.Section("g_depth"), 3, 1);
  o.g_image = ReadResnetGeneratorOptions(config.Section("g_image"), 1, 3);
  o.d_depth = ReadPatchDiscriminatorOptions(config.Section("d_depth"), 1);
  o.d_image = ReadPatchDiscriminatorOptions(config.Section("d_image"), 3);
  const ConfigReader losses = config.Section("losses");
  o.losses.beta = losses.Get<double>("beta");
  o.losses.gamma = losses.Get<double>("gamma");
  o.losses.delta = losses.Get<double>("delta");
  o.losses.tau1 = losses.Get<double>("tau1");
  o.losses.tau2 = losses.Get<double>("tau2");
  o.losses.eta = losses.Get<double>("eta");
  o.losses.warmup_epochs = losses.Get<int>("warmup_epochs");
  o.losses.pose_gradients = losses.Get<bool>("pose_gradients", o.losses.pose_gradients);
  const ConfigReader train = config.Section("train");
  o.epochs = train.Get<int>("epochs");
  o.lr = train.Get<double>("lr");
  o.decay_epochs = train.Get<int>("decay_epochs", o.decay_epochs);
  train.GetRange("betas", &o.beta1, &o.beta2);
  o.batch_size = train.Get<int>("batch_size");
  o.seed = train.Get<int>("seed");
  o.max_frame_gap = train.Get<int>("max_frame_gap", o.max_frame_gap);
  o.image_pool = train.Get<int>("image_pool", o.image_pool);
  o.pairs_per_epoch = train.Get<int>("pairs_per_epoch", o.pairs_per_epoch);
  o.validation_frames = train.Get<int>("validation_frames", o.validation_frames);
  o.ema_decay = train.Get<double>("ema_decay", o.ema_decay);
  o.keep_epoch_weights = train.Get<bool>("keep_epoch_weights", o.keep_epoch_weights);
  config.CheckNoUnknownKeys();
  o.Check(config.source());
  return o;
}

std::string DepthTrainSummary::BriefReport() const {
  if (epochs.empty()) return "depth training: no epochs run";
  const DepthEpochReport& last = epochs.back();
  std::string report = Cat("depth training: epoch ", last.epoch, ", step ", last.step, ", G ", last.generator, ", D ",
                           last.d_depth + last.d_image);
  if (last.validated)
    report += Cat(", validation RMSE ", last.validation.rmse_mean_mm, " mm, MAE ", last.validation.mae_mean_mm,
                  " mm, NCC ", last.validation.ncc_mean, ", SSIM ", last.validation.ssim_mean, ", scale drift ",
                  last.validation.scale_drift_mean);
  return report;
}

namespace {

constexpr const char* kLogHeader =
    "epoch,step,generator,adversarial,cycle,identity,rec_xhat,rec_x,gc,d_depth,d_image,val_ssim,val_ncc,val_mae_mm,"
    "val_rmse_mm,val_scale_drift,seconds";

std::string LogCsv(const std::vector<DepthEpochReport>& epochs) {
  std::ostringstream out;
  out << kLogHeader << '\n';
  for (const DepthEpochReport& e : epochs) {
    out << e.epoch << ',' << e.step << ',' << e.generator << ',' << e.adversarial << ',' << e.cycle << ','
        << e.identity << ',' << e.rec_xhat << ',' << e.rec_x << ',' << e.gc << ',' << e.d_depth << ',' << e.d_image;
    if (e.validated)
      out << ',' << e.validation.ssim_mean << ',' << e.validation.ncc_mean << ',' << e.validation.mae_mean_mm << ','
          << e.validation.rmse_mean_mm << ',' << e.validation.scale_drift_mean;
    else
      out << ",,,,,";
    out << ',' << e.seconds << '\n';
  }
  return out.str();
}

// The log of a run up to (and including) `last_epoch`, for a resumed run's summary.
std::vector<DepthEpochReport> ReadLog(const std::string& path, int last_epoch) {
  std::vector<DepthEpochReport> epochs;
  ReadTrainingLog(path, kLogHeader, "depth training log", [&](const std::vector<std::string>& f) {
    DepthEpochReport r;
    r.epoch = std::stoi(f[0]);
    r.step = std::stoll(f[1]);
    double* values[] = {&r.generator, &r.adversarial, &r.cycle, &r.identity, &r.rec_xhat,
                        &r.rec_x,     &r.gc,          &r.d_depth, &r.d_image};
    for (int k = 0; k < 9; ++k) *values[k] = std::stod(f[2 + k]);
    r.validated = !f[11].empty();
    if (r.validated) {
      r.validation.ssim_mean = std::stod(f[11]);
      r.validation.ncc_mean = std::stod(f[12]);
      r.validation.mae_mean_mm = std::stod(f[13]);
      r.validation.rmse_mean_mm = std::stod(f[14]);
      r.validation.scale_drift_mean = std::stod(f[15]);
    }
    r.seconds = std::stod(f[16]);
    if (r.epoch <= last_epoch) epochs.push_back(r);
  });
  return epochs;
}

cv::Mat3b PlotLog(const std::vector<DepthEpochReport>& epochs) {
  std::vector<CurveSeries> generator = {{"cycle", {}, {}}, {"identity", {}, {}}, {"adversarial", {}, {}}};
  std::vector<CurveSeries> consistency = {{"rec_xhat", {}, {}}, {"rec_x", {}, {}}, {"gc", {}, {}}};
  std::vector<CurveSeries> discriminators = {{"D_depth", {}, {}}, {"D_image", {}, {}}};
  std::vector<CurveSeries> validation = {{"RMSE (mm)", {}, {}}, {"MAE (mm)", {}, {}}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const DepthEpochReport& e : epochs) {
    const bool warm_up = e.rec_x == 0 && e.rec_xhat == 0 && e.gc == 0;
    const double values[] = {e.cycle, e.identity, e.adversarial, warm_up ? nan : e.rec_xhat, warm_up ? nan : e.rec_x,
                             warm_up ? nan : e.gc, e.d_depth, e.d_image,
                             e.validated ? e.validation.rmse_mean_mm : nan, e.validated ? e.validation.mae_mean_mm : nan};
    int k = 0;
    for (std::vector<CurveSeries>* group : {&generator, &consistency, &discriminators, &validation})
      for (CurveSeries& s : *group) {
        s.x.push_back(e.epoch);
        s.y.push_back(values[k++]);
      }
  }
  return PlotCurves({{"generator terms", generator}, {"consistency terms (unweighted)", consistency},
                     {"discriminators", discriminators}, {"validation (held-out, true depth)", validation}},
                    "epoch");
}

// A pool's state as tensors, so a resumed run swaps the same fakes.
void SavePool(const ImagePool& pool, const std::string& key, torch::serialize::OutputArchive& archive) {
  torch::serialize::OutputArchive sub;
  pool.Save(sub);
  archive.write(key, sub);
}
void LoadPool(ImagePool& pool, const std::string& key, torch::serialize::InputArchive& archive) {
  torch::serialize::InputArchive sub;
  archive.read(key, sub);
  pool.Load(sub);
}

// Held-out frames with their true depth (mm, at the profile's size).
struct ValidationSet {
  std::vector<cv::Mat3b> frames;
  std::vector<cv::Mat1f> depth;
  std::vector<cv::Mat1b> masks;
};

ValidationSet LoadValidation(const std::string& root, int size, int count, int threads) {
  ValidationSet set;
  if (root.empty()) return set;
  const std::vector<FrameSequence> sequences = LoadFrameSequences(root, size, threads);
  int64_t total = 0;
  for (const FrameSequence& s : sequences) total += static_cast<int64_t>(s.frames.size());
  // Evenly spaced frames over all sequences.
  const int64_t step = std::max<int64_t>(1, total / count);
  int64_t index = 0;
  for (const FrameSequence& s : sequences) {
    const std::vector<std::string> depth_files = ListFrames((fs::path(s.path) / "depth").string());
    if (depth_files.size() != s.frames.size())
      throw Error(Cat(s.path, ": ", s.frames.size(), " frames but ", depth_files.size(), " depth maps (validation)"));
    for (size_t i = 0; i < s.frames.size(); ++i, ++index) {
      if (index % step != 0 || static_cast<int>(set.frames.size()) >= count) continue;
      const cv::Mat1f depth = ReadDepthPng(depth_files[i]);
      set.frames.push_back(s.frames[i]);
      set.depth.push_back(s.preparer->PrepareDepth(depth, depth_files[i]));
      set.masks.push_back(s.mask);
    }
  }
  return set;
}

// A step's losses, as the ranks averaged them: the generator's (total, adversarial, cycle, identity, rec_xhat,
// rec_x, gc) and the discriminators' (depth, image).
void AddStepLosses(DepthEpochReport* report, const std::vector<double>& g, const std::vector<double>& d) {
  report->generator += g[0];
  report->adversarial += g[1];
  report->cycle += g[2];
  report->identity += g[3];
  report->rec_xhat += g[4];
  report->rec_x += g[5];
  report->gc += g[6];
  report->d_depth += d[0];
  report->d_image += d[1];
}

// A frozen pose net for the real pair's consistency terms; none when their weights are 0.
PoseNet LoadFrozenPoseNet(const DepthTrainOptions& options, const std::string& pose_net_dir,
                          const std::string& config_source, torch::Device device) {
  if (!options.losses.NeedsPoseNet()) return PoseNet{nullptr};
  if (pose_net_dir.empty())
    throw Error(Cat(config_source, ": losses.tau2/eta > 0 need a trained pose net (--pose-net DIR)"));
  PoseNet pose_net = LoadTrainedPoseNet(pose_net_dir, options.image_size, options.z_max_mm);
  pose_net->to(device);
  pose_net->eval();
  for (torch::Tensor& p : pose_net->parameters()) p.set_requires_grad(false);
  return pose_net;
}

// The frames a run trains and validates on, loaded once.
struct DepthTrainingData {
  std::vector<FrameSequence> real;
  std::vector<DepthSequence> virtual_depth;
  ValidationSet validation;
  // Where each sequence's frames begin among all of its kind's (the pairs' draws), and their total last.
  std::vector<int64_t> real_offsets = {0}, virtual_offsets = {0};
  // Per real sequence: its intrinsics and scope mask (1 inside) as the losses take them.
  std::vector<torch::Tensor> real_intrinsics, real_masks;
  int64_t RealFrames() const { return real_offsets.back(); }
};

DepthTrainingData LoadDepthTrainingData(const DepthTrainRequest& request, const DepthTrainOptions& options) {
  DepthTrainingData data;
  data.real = LoadFrameSequences(request.real_root, options.image_size, request.threads);
  data.virtual_depth = LoadDepthSequences(request.virtual_root, options.image_size);
  data.validation =
      LoadValidation(request.validation_root, options.image_size, options.validation_frames, request.threads);
  for (const DepthSequence& s : data.virtual_depth)
    data.virtual_offsets.push_back(data.virtual_offsets.back() + s.depth.size());
  for (const FrameSequence& s : data.real) data.real_offsets.push_back(data.real_offsets.back() + s.frames.size());
  for (const auto& [offsets, root] :
       {std::pair{&data.real_offsets, request.real_root}, {&data.virtual_offsets, request.virtual_root}})
    if (!HasFramePairs(*offsets)) throw Error(Cat(root, ": no sequence of two frames or more (training draws pairs)"));
  for (const FrameSequence& s : data.real) {
    data.real_intrinsics.push_back(IntrinsicsTensor(s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy));
    data.real_masks.push_back(s.mask.empty() ? torch::ones({1, options.image_size, options.image_size})
                                             : DepthToTensor({cv::Mat1f(s.mask) / 255.0f})[0]);
  }
  return data;
}

// The four nets of the CycleGAN, G_depth's weight average, their optimisers, the pools of fakes and the counters:
// the state one training step changes, all of which a checkpoint holds.
class DepthTrainer {
 public:
  // Fresh nets as torch's generator, seeded by the caller, draws them.
  DepthTrainer(const DepthTrainOptions& options, torch::Device device, DataParallel& parallel, PoseNet pose_net,
               const DepthTrainingData& data)
      : options_(options),
        w_(options.losses),
        device_(device),
        parallel_(parallel),
        pose_net_(std::move(pose_net)),
        data_(data),
        g_depth_(options.g_depth),
        g_image_(options.g_image),
        d_depth_(options.d_depth),
        d_image_(options.d_image),
        averaging_(options.ema_decay > 0),
        g_depth_shipped_(averaging_ ? ResnetGenerator(options.g_depth) : g_depth_),
        depth_pool_(options.image_pool, uint64_t(options.seed) * 2 + 1),
        image_pool_(options.image_pool, uint64_t(options.seed) * 2 + 2) {
    nets_ = {{averaging_ ? "g_depth_training.pt" : "g_depth.pt", g_depth_.get(), options.g_depth.Describe()},
             {"g_image.pt", g_image_.get(), options.g_image.Describe()},
             {"d_depth.pt", d_depth_.get(), options.d_depth.Describe()},
             {"d_image.pt", d_image_.get(), options.d_image.Describe()}};
    for (const CheckpointedNet& n : nets_) {
      InitNormal(*n.net);
      n.net->to(device);
    }
    if (averaging_) {  // starts as the initial G_depth
      g_depth_shipped_->to(device);
      CopyWeights(*g_depth_, *g_depth_shipped_);
      nets_.push_back({"g_depth.pt", g_depth_shipped_.get(), options.g_depth.Describe()});
    }
    g_parameters_ = g_depth_->parameters();
    d_parameters_ = d_depth_->parameters();
    for (const torch::Tensor& p : g_image_->parameters()) g_parameters_.push_back(p);
    for (const torch::Tensor& p : d_image_->parameters()) d_parameters_.push_back(p);
    const auto adam_options = torch::optim::AdamOptions(options.lr).betas({options.beta1, options.beta2});
    g_adam_.emplace(g_parameters_, adam_options);
    d_adam_.emplace(d_parameters_, adam_options);
  }

  // The state of a checkpoint (out/checkpoint.pt; a run from before checkpoints held their nets: its nets' files).
  void Resume(const std::string& checkpoint_path, const fs::path& out) {
    torch::serialize::InputArchive archive, g_archive, d_archive;
    LoadArchive(archive, checkpoint_path);
    for (const CheckpointedNet& n : nets_)
      if (!ReadNet(archive, "net/" + n.file, *n.net, n.architecture, checkpoint_path)) {
        LogWarning(Cat(checkpoint_path, ": holds no ", n.file, " (a run from before checkpoints held their nets); ",
                       "resuming from ", n.file));
        LoadNet(*n.net, n.architecture, (out / n.file).string());
      }
    archive.read("g_optimizer", g_archive);
    archive.read("d_optimizer", d_archive);
    g_adam_->load(g_archive);
    d_adam_->load(d_archive);
    for (const CheckpointedNet& n : nets_) n.net->to(device_);  // loaded to the CPU; the run may be on CUDA
    MoveAdamState(*g_adam_, device_);
    MoveAdamState(*d_adam_, device_);
    LoadPool(depth_pool_, "depth_pool", archive);
    LoadPool(image_pool_, "image_pool", archive);
    torch::Tensor state;
    archive.read("epoch_step", state);
    epochs_done_ = int(state[0].item<int64_t>());
    step_ = state[1].item<int64_t>();
    torch::Tensor best;
    if (archive.try_read("best_rmse_mm", best)) best_rmse_mm_ = best.item<double>();
  }

  // Every rank starts from rank 0's nets (a fresh run's seeds agree; this makes sure).
  void BroadcastFromRoot() {
    for (const CheckpointedNet& n : nets_) parallel_.BroadcastFromRoot(*n.net);
  }

  int EpochsDone() const { return epochs_done_; }
  int64_t Step() const { return step_; }
  int64_t PairsPerEpoch() const {
    return options_.pairs_per_epoch > 0 ? options_.pairs_per_epoch : data_.RealFrames();
  }
  // The consistency terms wait for the warm-up to end.
  bool WarmingUp(int epoch) const { return epoch < w_.warmup_epochs && (w_.tau1 > 0 || w_.NeedsPoseNet()); }

  // One epoch's steps (`bar` shows them); the report's losses are the epoch's means.
  DepthEpochReport TrainEpoch(int epoch, ProgressBar& bar) {
    const bool warmed_up = epoch >= w_.warmup_epochs;
    const bool generated_consistency = warmed_up && w_.tau1 > 0;  // true depth and poses: no pose net
    const bool consistency = warmed_up && w_.NeedsPoseNet();      // the real pair's terms
    // The epoch's draws come from (seed, epoch): a resumed run makes the same ones. A real pair and a virtual
    // pair (t - n, t) each, n in [1, max_frame_gap].
    std::mt19937_64 rng(uint64_t(options_.seed) * 1000003 + uint64_t(epoch));
    const int64_t pair_count = PairsPerEpoch();
    std::vector<FramePair> pairs, virtual_pairs;
    while (static_cast<int64_t>(pairs.size()) < pair_count) {
      pairs.push_back(DrawFramePair(data_.real_offsets, options_.max_frame_gap, rng));
      virtual_pairs.push_back(DrawFramePair(data_.virtual_offsets, options_.max_frame_gap, rng));
    }
    // CycleGAN's schedule: constant, then linearly towards 0 over the last decay_epochs.
    const double lr = options_.lr * (1 - std::max(0, epoch + 1 - (options_.epochs - options_.decay_epochs)) /
                                             double(options_.decay_epochs + 1));
    for (torch::optim::Adam* adam : {&*g_adam_, &*d_adam_})
      static_cast<torch::optim::AdamOptions&>(adam->param_groups()[0].options()).lr(lr);
    for (const CheckpointedNet& n : nets_) n.net->train();
    DepthEpochReport report;
    int batches = 0;
    // A global batch of batch_size pairs a rank; each rank takes its share of it (all of it, alone).
    const int64_t global_batch = int64_t(options_.batch_size) * parallel_.WorldSize();
    for (int64_t global_begin = 0; global_begin < pair_count; global_begin += global_batch) {
      const int64_t global_end = std::min<int64_t>(pair_count, global_begin + global_batch);
      const auto [begin, end] = parallel_.Share(global_begin, global_end);
      ++batches;
      if (begin == end) {  // a rank with no share still takes part in the step's two all-reduces
        StepWithoutShare(&report);
        continue;
      }
      StepOnPairs(std::vector<FramePair>(pairs.begin() + begin, pairs.begin() + end),
                  std::vector<FramePair>(virtual_pairs.begin() + begin, virtual_pairs.begin() + end),
                  generated_consistency, consistency, &report);
      bar.Update(global_end, Cat("G ", report.generator / batches, " D ", (report.d_depth + report.d_image) / batches));
    }
    for (double* v : {&report.generator, &report.adversarial, &report.cycle, &report.identity, &report.rec_xhat,
                      &report.rec_x, &report.gc, &report.d_depth, &report.d_image})
      *v /= std::max(1, batches);
    report.epoch = epoch + 1;
    report.step = step_;
    return report;
  }

  // The shipped G_depth on the held-out frames into `report`, and the epoch's mosaic into `mosaic` ("" = none):
  // frame | predicted depth | true depth | |error| (0-20 mm); without a validation set, the first real frames.
  void Validate(int epoch, DepthEpochReport* report, const std::string& mosaic) {
    torch::NoGradGuard no_grad;
    g_depth_->eval();
    g_depth_shipped_->eval();
    const double z_max = options_.z_max_mm;
    const auto predict = [&](ResnetGenerator& net, const cv::Mat3b& frame) {
      return PredictDepth(net, {frame}, z_max, device_).front();
    };
    const ValidationSet& validation = data_.validation;
    std::vector<cv::Mat3b> tiles;
    const bool have_truth = !validation.frames.empty();
    const std::vector<cv::Mat3b>& shown = have_truth ? validation.frames : data_.real.front().frames;
    std::vector<DepthFrameMetrics> metrics, training_metrics;
    const int count = have_truth ? int(shown.size()) : std::min<int>(4, shown.size());
    for (int i = 0; i < count; ++i) {
      const cv::Mat1f predicted = predict(g_depth_shipped_, shown[i]);
      if (have_truth) metrics.push_back(EvaluateDepthFrame(validation.depth[i], predicted, z_max, validation.masks[i]));
      if (have_truth && averaging_)  // how much the average gains over the weights being trained
        training_metrics.push_back(
            EvaluateDepthFrame(validation.depth[i], predict(g_depth_, shown[i]), z_max, validation.masks[i]));
      if (i >= 4) continue;
      tiles.push_back(shown[i]);
      tiles.push_back(ColorizeDepth(predicted, z_max));
      if (have_truth) {
        tiles.push_back(ColorizeDepth(validation.depth[i], z_max));
        tiles.push_back(ColorizeDepthError(predicted, validation.depth[i], z_max));
      }
    }
    if (have_truth) {
      report->validated = true;
      report->validation = SummarizeDepth(metrics);
      if (averaging_)
        LogInfo(Cat("epoch ", epoch + 1, " validation RMSE: average ", report->validation.rmse_mean_mm,
                    " mm, weights being trained ", SummarizeDepth(training_metrics).rmse_mean_mm, " mm"));
    }
    if (!mosaic.empty()) WriteImage(mosaic, TileImages(tiles, have_truth ? 4 : 2, 128));
  }

  // The nets for their users (g_depth as the tracker loads it; the best so far on the held-out set, GAN training
  // wandering from epoch to epoch; the epoch's with keep_epoch_weights); then the checkpoint, which holds them
  // again with the optimisers, pools and counters: one file, the whole state a resume starts from.
  void SaveEpoch(const DepthEpochReport& report, const fs::path& out, const std::string& checkpoint_path) {
    for (const CheckpointedNet& n : nets_) SaveNet(*n.net, n.architecture, (out / n.file).string());
    if (report.validated && report.validation.rmse_mean_mm < best_rmse_mm_) {
      best_rmse_mm_ = report.validation.rmse_mean_mm;
      SaveNet(*g_depth_shipped_, options_.g_depth.Describe(), (out / "g_depth_best.pt").string());
    }
    if (options_.keep_epoch_weights) {
      fs::create_directories(out / "epochs");
      char name[32];
      std::snprintf(name, sizeof(name), "g_depth_%03d.pt", report.epoch);
      SaveNet(*g_depth_shipped_, options_.g_depth.Describe(), (out / "epochs" / name).string());
    }
    torch::serialize::OutputArchive archive, g_archive, d_archive;
    for (const CheckpointedNet& n : nets_) WriteNet(archive, "net/" + n.file, *n.net, n.architecture);
    g_adam_->save(g_archive);
    d_adam_->save(d_archive);
    archive.write("g_optimizer", g_archive);
    archive.write("d_optimizer", d_archive);
    SavePool(depth_pool_, "depth_pool", archive);
    SavePool(image_pool_, "image_pool", archive);
    archive.write("epoch_step", torch::tensor({int64_t(report.epoch), step_}));
    archive.write("best_rmse_mm", torch::tensor(best_rmse_mm_, torch::kFloat64));
    SaveArchive(archive, checkpoint_path);
  }

 private:
  // What a checkpoint saves and a resume loads; g_depth.pt is always the shipped net.
  struct CheckpointedNet {
    std::string file;
    torch::nn::Module* net;
    std::string architecture;
  };

  // The generators' step, then the discriminators' (on pooled fakes), on this rank's share of a global batch.
  void StepOnPairs(const std::vector<FramePair>& real_pairs, const std::vector<FramePair>& virtual_pairs,
                   bool generated_consistency, bool consistency, DepthEpochReport* report) {
    const int b = static_cast<int>(real_pairs.size());
    const double z_max = options_.z_max_mm;
    std::vector<cv::Mat3b> frames(2 * b);
    std::vector<torch::Tensor> intrinsics, masks;
    for (int i = 0; i < b; ++i) {
      const FramePair& p = real_pairs[i];
      const FrameSequence& s = data_.real[p.sequence];
      frames[i] = s.frames[p.previous];
      frames[b + i] = s.frames[p.current];
      intrinsics.push_back(data_.real_intrinsics[p.sequence]);
      masks.push_back(data_.real_masks[p.sequence]);
    }
    const VirtualPairBatch virtual_batch = MakeVirtualPairBatch(data_.virtual_depth, virtual_pairs);
    const torch::Tensor x = FramesToTensor(frames).to(device_);            // (2b,3,S,S) prev | cur
    const torch::Tensor virtual_mm = virtual_batch.depth_mm.to(device_);  // (2b,1,S,S) prev | cur
    const torch::Tensor z = NormalizeTrueDepth(virtual_mm, z_max);
    const torch::Tensor K = torch::stack(intrinsics).to(torch::kFloat32).to(device_);
    const torch::Tensor mask = torch::stack(masks).to(device_);

    // Generators.
    double rec_xhat_value = 0, rec_x_value = 0, gc_value = 0;
    const torch::Tensor z_hat = g_depth_->forward(x), x_cycle = g_image_->forward(z_hat);
    const torch::Tensor x_hat = g_image_->forward(z), z_cycle = g_depth_->forward(x_hat);
    const torch::Tensor adversarial =
        LsganGeneratorLoss(d_depth_->forward(z_hat)) + LsganGeneratorLoss(d_image_->forward(x_hat));
    const torch::Tensor cycle = L1Loss(x_cycle, x) + L1Loss(z_cycle, z);
    const torch::Tensor identity =
        L1Loss(g_depth_->forward(DepthAsImage(z)), z) + L1Loss(g_image_->forward(ImageAsDepth(x)), x);
    torch::Tensor generator = w_.delta * adversarial + w_.beta * cycle + w_.gamma * identity;
    if (generated_consistency) {
      const torch::Tensor rec_xhat = GeneratedViewConsistencyLoss(
          x_hat.slice(0, 0, b), x_hat.slice(0, b), virtual_mm.slice(0, 0, b), virtual_mm.slice(0, b),
          virtual_batch.prev_from_cur.to(device_), virtual_batch.K.to(device_));
      generator = generator + w_.tau1 * rec_xhat;
      rec_xhat_value = rec_xhat.item<double>();
    }
    if (consistency) {
      const torch::Tensor z_prev = z_hat.slice(0, 0, b), z_cur = z_hat.slice(0, b);
      // P^ = PoseNet(z_(t-n), z_t) = (t-n)_from_t: the source_from_target of the inverse warp.
      torch::Tensor pose;
      if (w_.pose_gradients) {
        pose = pose_net_->forward(z_prev, z_cur);
      } else {
        torch::NoGradGuard no_grad;
        pose = pose_net_->forward(z_prev.detach(), z_cur.detach());
      }
      const torch::Tensor prev_from_cur = PoseVectorToMatrix(pose);
      const RealPairLosses real_losses =
          RealPairConsistencyLosses(x.slice(0, 0, b), x.slice(0, b), DenormalizeDepth(z_prev, z_max),
                                    DenormalizeDepth(z_cur, z_max), prev_from_cur, K, mask);
      generator = generator + w_.tau2 * real_losses.rec_x + w_.eta * real_losses.gc;
      rec_x_value = real_losses.rec_x.item<double>();
      gc_value = real_losses.gc.item<double>();
    }
    g_adam_->zero_grad();
    generator.backward();
    const std::vector<double> g = parallel_.AverageGradients(
        g_parameters_, b,
        {generator.item<double>(), adversarial.item<double>(), cycle.item<double>(), identity.item<double>(),
         rec_xhat_value, rec_x_value, gc_value});
    g_adam_->step();
    if (averaging_) UpdateWeightAverage(*g_depth_shipped_, *g_depth_, options_.ema_decay);

    // Discriminators, on pooled fakes.
    const torch::Tensor d_depth_loss =
        LsganDiscriminatorLoss(d_depth_->forward(z), d_depth_->forward(depth_pool_.Query(z_hat.detach())));
    const torch::Tensor d_image_loss =
        LsganDiscriminatorLoss(d_image_->forward(x), d_image_->forward(image_pool_.Query(x_hat.detach())));
    d_adam_->zero_grad();
    (d_depth_loss + d_image_loss).backward();
    const std::vector<double> d =
        parallel_.AverageGradients(d_parameters_, b, {d_depth_loss.item<double>(), d_image_loss.item<double>()});
    d_adam_->step();
    ++step_;
    AddStepLosses(report, g, d);
  }

  // A rank with no share of a global batch: its part of the two all-reduces, and the steps the others take.
  void StepWithoutShare(DepthEpochReport* report) {
    g_adam_->zero_grad();
    const std::vector<double> g = parallel_.AverageGradients(g_parameters_, 0, std::vector<double>(7, 0.0));
    g_adam_->step();
    if (averaging_) UpdateWeightAverage(*g_depth_shipped_, *g_depth_, options_.ema_decay);
    d_adam_->zero_grad();
    const std::vector<double> d = parallel_.AverageGradients(d_parameters_, 0, {0.0, 0.0});
    d_adam_->step();
    ++step_;
    AddStepLosses(report, g, d);
  }

  const DepthTrainOptions& options_;
  const DepthLossWeights& w_;
  const torch::Device device_;
  DataParallel& parallel_;
  PoseNet pose_net_;
  const DepthTrainingData& data_;
  ResnetGenerator g_depth_, g_image_;
  PatchDiscriminator d_depth_, d_image_;
  const bool averaging_;
  ResnetGenerator g_depth_shipped_;  // validated and shipped: the weight average when there is one
  std::vector<CheckpointedNet> nets_;
  std::vector<torch::Tensor> g_parameters_, d_parameters_;
  std::optional<torch::optim::Adam> g_adam_, d_adam_;  // made once the nets are initialised and on the device
  ImagePool depth_pool_, image_pool_;
  int epochs_done_ = 0;
  int64_t step_ = 0;
  double best_rmse_mm_ = std::numeric_limits<double>::infinity();  // of g_depth_best.pt
};

}  // namespace

DepthTrainSummary TrainDepthNet(const ConfigReader& config, const DepthTrainRequest& request) {
  const DepthTrainOptions options = ReadDepthTrainOptions(config);
  const torch::Device device = DeviceOfRank(ResolveDevice(options.device, config.source()), options.device,
                                            request.distributed.local_rank);
  const fs::path out(request.out_dir);
  const std::string checkpoint_path = (out / "checkpoint.pt").string();
  DataParallel parallel(request.distributed);
  if (parallel.WorldSize() > 1) LogInfo(Cat(parallel.Describe(), ": ddvnb-train depth"));
  const bool writes = parallel.IsRoot();
  CheckRunFolder(checkpoint_path, request.resume);
  // Held to the end by the rank that writes; taken first, so that a clash fails before any loading.
  std::optional<FolderLock> out_lock;
  if (writes) out_lock.emplace(request.out_dir, "ddvnb-train depth");
  if (request.resume) CheckResumedConfig((out / "depth.yaml").string(), config);

  // Everything that can fail on bad input fails here, before any training.
  PoseNet pose_net = LoadFrozenPoseNet(options, request.pose_net_dir, config.source(), device);
  const DepthTrainingData data = LoadDepthTrainingData(request, options);
  std::vector<TrainingDataSource> sources = {{"real", request.real_root, data.RealFrames()},
                                             {"virtual", request.virtual_root, data.virtual_offsets.back()}};
  if (!request.validation_root.empty())
    sources.push_back({"validation", request.validation_root, static_cast<int64_t>(data.validation.frames.size())});
  if (writes) RecordTrainingData(request.out_dir, sources, request.resume);

  torch::manual_seed(options.seed);
  DepthTrainer trainer(options, device, parallel, std::move(pose_net), data);
  DepthTrainSummary summary;
  if (request.resume) {
    trainer.Resume(checkpoint_path, out);
    summary.epochs = ReadLog((out / "train_log.csv").string(), trainer.EpochsDone());
    if (writes) WriteImage((out / "train_log.png").string(), PlotLog(summary.epochs));
    LogInfo(Cat("resuming depth training at epoch ", trainer.EpochsDone() + 1, ", step ", trainer.Step()));
  }
  trainer.BroadcastFromRoot();
  if (writes) {
    fs::create_directories(out / "mosaics");
    config.SaveEffective((out / "depth.yaml").string());
  }
  LogInfo(Cat("depth training on ", device.str(), " (device ", options.device, "), ", parallel.Describe()));

  for (int epoch = trainer.EpochsDone(); epoch < options.epochs; ++epoch) {
    const auto start = std::chrono::steady_clock::now();
    ProgressBar bar(Cat(parallel.WorldSize() > 1 ? Cat("rank ", parallel.Rank(), ": ") : "", "depth epoch ", epoch + 1,
                        "/", options.epochs, trainer.WarmingUp(epoch) ? " (warm-up)" : ""),
                    trainer.PairsPerEpoch(), "pair");
    DepthEpochReport report = trainer.TrainEpoch(epoch, bar);
    char mosaic[32];
    std::snprintf(mosaic, sizeof(mosaic), "epoch_%03d.png", epoch + 1);
    trainer.Validate(epoch, &report, writes ? (out / "mosaics" / mosaic).string() : "");
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bar.Finish(report.validated ? Cat("G ", report.generator, ", validation RMSE ", report.validation.rmse_mean_mm,
                                      " mm, scale drift ", report.validation.scale_drift_mean)
                                : Cat("G ", report.generator));
    summary.epochs.push_back(report);
    if (!writes) continue;
    trainer.SaveEpoch(report, out, checkpoint_path);  // the log last
    WriteFileAtomically((out / "train_log.csv").string(), LogCsv(summary.epochs));
    WriteImage((out / "train_log.png").string(), PlotLog(summary.epochs));
  }
  return summary;
}

}  // namespace ddvnb
