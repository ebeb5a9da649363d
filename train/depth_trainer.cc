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

}  // namespace

DepthTrainSummary TrainDepthNet(const ConfigReader& config, const DepthTrainRequest& request) {
  const DepthTrainOptions options = ReadDepthTrainOptions(config);
  const DepthLossWeights& w = options.losses;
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
  PoseNet pose_net{nullptr};
  if (w.NeedsPoseNet()) {
    if (request.pose_net_dir.empty())
      throw Error(Cat(config.source(), ": losses.tau2/eta > 0 need a trained pose net (--pose-net DIR)"));
    pose_net = LoadTrainedPoseNet(request.pose_net_dir, options.image_size, options.z_max_mm);
    pose_net->to(device);
    pose_net->eval();
    for (torch::Tensor& p : pose_net->parameters()) p.set_requires_grad(false);
  }
  const std::vector<FrameSequence> real = LoadFrameSequences(request.real_root, options.image_size, request.threads);
  const std::vector<DepthSequence> virtual_depth = LoadDepthSequences(request.virtual_root, options.image_size);
  const ValidationSet validation =
      LoadValidation(request.validation_root, options.image_size, options.validation_frames, request.threads);
  std::vector<int64_t> virtual_offsets = {0}, real_offsets = {0};
  for (const DepthSequence& s : virtual_depth) virtual_offsets.push_back(virtual_offsets.back() + s.depth.size());
  for (const FrameSequence& s : real) real_offsets.push_back(real_offsets.back() + s.frames.size());
  const int64_t real_frames = real_offsets.back();
  for (const auto& [offsets, root] : {std::pair{&real_offsets, request.real_root}, {&virtual_offsets, request.virtual_root}})
    if (!HasFramePairs(*offsets)) throw Error(Cat(root, ": no sequence of two frames or more (training draws pairs)"));
  // Per real sequence, once: its intrinsics and scope mask (1 inside) as the losses take them.
  std::vector<torch::Tensor> real_intrinsics, real_masks;
  for (const FrameSequence& s : real) {
    real_intrinsics.push_back(IntrinsicsTensor(s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy));
    real_masks.push_back(s.mask.empty() ? torch::ones({1, options.image_size, options.image_size})
                                        : DepthToTensor({cv::Mat1f(s.mask) / 255.0f})[0]);
  }
  std::vector<TrainingDataSource> data = {{"real", request.real_root, real_frames},
                                          {"virtual", request.virtual_root, virtual_offsets.back()}};
  if (!request.validation_root.empty())
    data.push_back({"validation", request.validation_root, static_cast<int64_t>(validation.frames.size())});
  if (writes) RecordTrainingData(request.out_dir, data, request.resume);

  torch::manual_seed(options.seed);
  ResnetGenerator g_depth(options.g_depth), g_image(options.g_image);
  PatchDiscriminator d_depth(options.d_depth), d_image(options.d_image);
  const bool averaging = options.ema_decay > 0;
  // The G_depth that is validated and shipped: the weight average when there is one.
  ResnetGenerator g_depth_shipped = averaging ? ResnetGenerator(options.g_depth) : g_depth;
  // What a checkpoint saves and a resume loads; g_depth.pt is always the shipped net.
  struct CheckpointedNet {
    std::string file;
    torch::nn::Module* net;
    std::string architecture;
  };
  std::vector<CheckpointedNet> nets = {
      {averaging ? "g_depth_training.pt" : "g_depth.pt", g_depth.get(), options.g_depth.Describe()},
      {"g_image.pt", g_image.get(), options.g_image.Describe()},
      {"d_depth.pt", d_depth.get(), options.d_depth.Describe()},
      {"d_image.pt", d_image.get(), options.d_image.Describe()}};
  for (const CheckpointedNet& n : nets) {
    InitNormal(*n.net);
    n.net->to(device);
  }
  if (averaging) {  // starts as the initial G_depth
    g_depth_shipped->to(device);
    CopyWeights(*g_depth, *g_depth_shipped);
    nets.push_back({"g_depth.pt", g_depth_shipped.get(), options.g_depth.Describe()});
  }
  std::vector<torch::Tensor> g_parameters = g_depth->parameters(), d_parameters = d_depth->parameters();
  for (const torch::Tensor& p : g_image->parameters()) g_parameters.push_back(p);
  for (const torch::Tensor& p : d_image->parameters()) d_parameters.push_back(p);
  const auto adam_options = torch::optim::AdamOptions(options.lr).betas({options.beta1, options.beta2});
  torch::optim::Adam g_adam(g_parameters, adam_options), d_adam(d_parameters, adam_options);
  ImagePool depth_pool(options.image_pool, uint64_t(options.seed) * 2 + 1);
  ImagePool image_pool(options.image_pool, uint64_t(options.seed) * 2 + 2);

  DepthTrainSummary summary;
  int64_t step = 0;
  int first_epoch = 0;
  double best_rmse_mm = std::numeric_limits<double>::infinity();  // of g_depth_best.pt
  if (request.resume) {
    torch::serialize::InputArchive archive, g_archive, d_archive;
    LoadArchive(archive, checkpoint_path);
    for (const CheckpointedNet& n : nets)
      if (!ReadNet(archive, "net/" + n.file, *n.net, n.architecture, checkpoint_path)) {
        LogWarning(Cat(checkpoint_path, ": holds no ", n.file, " (a run from before checkpoints held their nets); ",
                       "resuming from ", n.file));
        LoadNet(*n.net, n.architecture, (out / n.file).string());
      }
    archive.read("g_optimizer", g_archive);
    archive.read("d_optimizer", d_archive);
    g_adam.load(g_archive);
    d_adam.load(d_archive);
    for (const CheckpointedNet& n : nets) n.net->to(device);  // loaded to the CPU; the run may be on CUDA
    MoveAdamState(g_adam, device);
    MoveAdamState(d_adam, device);
    LoadPool(depth_pool, "depth_pool", archive);
    LoadPool(image_pool, "image_pool", archive);
    torch::Tensor state;
    archive.read("epoch_step", state);
    first_epoch = int(state[0].item<int64_t>());
    step = state[1].item<int64_t>();
    torch::Tensor best;
    if (archive.try_read("best_rmse_mm", best)) best_rmse_mm = best.item<double>();
    summary.epochs = ReadLog((out / "train_log.csv").string(), first_epoch);
    if (writes) WriteImage((out / "train_log.png").string(), PlotLog(summary.epochs));
    LogInfo(Cat("resuming depth training at epoch ", first_epoch + 1, ", step ", step));
  }
  // Every rank starts from rank 0's nets (a fresh run's seeds agree; this makes sure).
  for (const CheckpointedNet& n : nets) parallel.BroadcastFromRoot(*n.net);
  if (writes) {
    fs::create_directories(out / "mosaics");
    config.SaveEffective((out / "depth.yaml").string());
  }
  LogInfo(Cat("depth training on ", device.str(), " (device ", options.device, "), ", parallel.Describe()));

  const double z_max = options.z_max_mm;
  for (int epoch = first_epoch; epoch < options.epochs; ++epoch) {
    const auto start = std::chrono::steady_clock::now();
    const bool warmed_up = epoch >= w.warmup_epochs;
    const bool generated_consistency = warmed_up && w.tau1 > 0;         // true depth and poses: no pose net
    const bool consistency = warmed_up && w.NeedsPoseNet();             // the real pair's terms
    // The epoch's draws come from (seed, epoch): a resumed run makes the same ones. A real pair and a virtual
    // pair (t - n, t) each, n in [1, max_frame_gap].
    std::mt19937_64 rng(uint64_t(options.seed) * 1000003 + uint64_t(epoch));
    const int64_t pair_count = options.pairs_per_epoch > 0 ? options.pairs_per_epoch : real_frames;
    std::vector<FramePair> pairs, virtual_pairs;
    while (static_cast<int64_t>(pairs.size()) < pair_count) {
      pairs.push_back(DrawFramePair(real_offsets, options.max_frame_gap, rng));
      virtual_pairs.push_back(DrawFramePair(virtual_offsets, options.max_frame_gap, rng));
    }
    // CycleGAN's schedule: constant, then linearly towards 0 over the last decay_epochs.
    const double lr = options.lr * (1 - std::max(0, epoch + 1 - (options.epochs - options.decay_epochs)) /
                                            double(options.decay_epochs + 1));
    for (torch::optim::Adam* adam : {&g_adam, &d_adam})
      static_cast<torch::optim::AdamOptions&>(adam->param_groups()[0].options()).lr(lr);
    for (const CheckpointedNet& n : nets) n.net->train();
    const bool warm_up = !warmed_up && (w.tau1 > 0 || w.NeedsPoseNet());
    ProgressBar bar(Cat(parallel.WorldSize() > 1 ? Cat("rank ", parallel.Rank(), ": ") : "", "depth epoch ", epoch + 1,
                        "/", options.epochs, warm_up ? " (warm-up)" : ""),
                    pair_count, "pair");
    DepthEpochReport report;
    int batches = 0;
    // A global batch of batch_size pairs a rank; each rank takes its share of it (all of it, alone).
    const int64_t global_batch = int64_t(options.batch_size) * parallel.WorldSize();
    for (int64_t global_begin = 0; global_begin < pair_count; global_begin += global_batch) {
      const int64_t global_end = std::min<int64_t>(pair_count, global_begin + global_batch);
      const auto [begin, end] = parallel.Share(global_begin, global_end);
      const int b = int(end - begin);
      if (b == 0) {  // a rank with no share still takes part in the step's two all-reduces
        g_adam.zero_grad();
        const std::vector<double> g = parallel.AverageGradients(g_parameters, 0, std::vector<double>(7, 0.0));
        g_adam.step();
        if (averaging) UpdateWeightAverage(*g_depth_shipped, *g_depth, options.ema_decay);
        d_adam.zero_grad();
        const std::vector<double> d = parallel.AverageGradients(d_parameters, 0, {0.0, 0.0});
        d_adam.step();
        AddStepLosses(&report, g, d);
        ++step;
        ++batches;
        continue;
      }
      std::vector<cv::Mat3b> frames(2 * b);
      std::vector<torch::Tensor> intrinsics, masks;
      for (int i = 0; i < b; ++i) {
        const FramePair& p = pairs[begin + i];
        const FrameSequence& s = real[p.sequence];
        frames[i] = s.frames[p.previous];
        frames[b + i] = s.frames[p.current];
        intrinsics.push_back(real_intrinsics[p.sequence]);
        masks.push_back(real_masks[p.sequence]);
      }
      const VirtualPairBatch virtual_batch = MakeVirtualPairBatch(
          virtual_depth, std::vector<FramePair>(virtual_pairs.begin() + begin, virtual_pairs.begin() + end));
      const torch::Tensor x = FramesToTensor(frames).to(device);                     // (2b,3,S,S) prev | cur
      const torch::Tensor virtual_mm = virtual_batch.depth_mm.to(device);           // (2b,1,S,S) prev | cur
      const torch::Tensor z = NormalizeTrueDepth(virtual_mm, z_max);
      const torch::Tensor K = torch::stack(intrinsics).to(torch::kFloat32).to(device);
      const torch::Tensor mask = torch::stack(masks).to(device);

      // Generators.
      double rec_xhat_value = 0, rec_x_value = 0, gc_value = 0;
      const torch::Tensor z_hat = g_depth->forward(x), x_cycle = g_image->forward(z_hat);
      const torch::Tensor x_hat = g_image->forward(z), z_cycle = g_depth->forward(x_hat);
      const torch::Tensor adversarial =
          LsganGeneratorLoss(d_depth->forward(z_hat)) + LsganGeneratorLoss(d_image->forward(x_hat));
      const torch::Tensor cycle = L1Loss(x_cycle, x) + L1Loss(z_cycle, z);
      const torch::Tensor identity =
          L1Loss(g_depth->forward(DepthAsImage(z)), z) + L1Loss(g_image->forward(ImageAsDepth(x)), x);
      torch::Tensor generator = w.delta * adversarial + w.beta * cycle + w.gamma * identity;
      if (generated_consistency) {
        const torch::Tensor rec_xhat = GeneratedViewConsistencyLoss(
            x_hat.slice(0, 0, b), x_hat.slice(0, b), virtual_mm.slice(0, 0, b), virtual_mm.slice(0, b),
            virtual_batch.prev_from_cur.to(device), virtual_batch.K.to(device));
        generator = generator + w.tau1 * rec_xhat;
        rec_xhat_value = rec_xhat.item<double>();
      }
      if (consistency) {
        const torch::Tensor z_prev = z_hat.slice(0, 0, b), z_cur = z_hat.slice(0, b);
        // P^ = PoseNet(z_(t-n), z_t) = (t-n)_from_t: the source_from_target of the inverse warp.
        torch::Tensor pose;
        if (w.pose_gradients) {
          pose = pose_net->forward(z_prev, z_cur);
        } else {
          torch::NoGradGuard no_grad;
          pose = pose_net->forward(z_prev.detach(), z_cur.detach());
        }
        const torch::Tensor prev_from_cur = PoseVectorToMatrix(pose);
        const RealPairLosses real_losses =
            RealPairConsistencyLosses(x.slice(0, 0, b), x.slice(0, b), DenormalizeDepth(z_prev, z_max),
                                      DenormalizeDepth(z_cur, z_max), prev_from_cur, K, mask);
        generator = generator + w.tau2 * real_losses.rec_x + w.eta * real_losses.gc;
        rec_x_value = real_losses.rec_x.item<double>();
        gc_value = real_losses.gc.item<double>();
      }
      g_adam.zero_grad();
      generator.backward();
      const std::vector<double> g = parallel.AverageGradients(
          g_parameters, b,
          {generator.item<double>(), adversarial.item<double>(), cycle.item<double>(), identity.item<double>(),
           rec_xhat_value, rec_x_value, gc_value});
      g_adam.step();
      if (averaging) UpdateWeightAverage(*g_depth_shipped, *g_depth, options.ema_decay);

      // Discriminators, on pooled fakes.
      const torch::Tensor d_depth_loss =
          LsganDiscriminatorLoss(d_depth->forward(z), d_depth->forward(depth_pool.Query(z_hat.detach())));
      const torch::Tensor d_image_loss =
          LsganDiscriminatorLoss(d_image->forward(x), d_image->forward(image_pool.Query(x_hat.detach())));
      d_adam.zero_grad();
      (d_depth_loss + d_image_loss).backward();
      const std::vector<double> d =
          parallel.AverageGradients(d_parameters, b, {d_depth_loss.item<double>(), d_image_loss.item<double>()});
      d_adam.step();

      ++step;
      ++batches;
      AddStepLosses(&report, g, d);
      bar.Update(global_end, Cat("G ", report.generator / batches, " D ", (report.d_depth + report.d_image) / batches));
    }
    for (double* v : {&report.generator, &report.adversarial, &report.cycle, &report.identity, &report.rec_xhat,
                      &report.rec_x, &report.gc, &report.d_depth, &report.d_image})
      *v /= std::max(1, batches);
    report.epoch = epoch + 1;
    report.step = step;

    // Validation and the epoch's mosaic: frame | predicted depth | true depth | |error| (0-20 mm).
    {
      torch::NoGradGuard no_grad;
      g_depth->eval();
      g_depth_shipped->eval();
      const auto predict = [&](ResnetGenerator& net, const cv::Mat3b& frame) {
        return PredictDepth(net, {frame}, z_max, device).front();
      };
      std::vector<cv::Mat3b> tiles;
      const bool have_truth = !validation.frames.empty();
      const std::vector<cv::Mat3b>& shown = have_truth ? validation.frames : real.front().frames;
      std::vector<DepthFrameMetrics> metrics, training_metrics;
      const int count = have_truth ? int(shown.size()) : std::min<int>(4, shown.size());
      for (int i = 0; i < count; ++i) {
        const cv::Mat1f predicted = predict(g_depth_shipped, shown[i]);
        if (have_truth) metrics.push_back(EvaluateDepthFrame(validation.depth[i], predicted, z_max, validation.masks[i]));
        if (have_truth && averaging)  // how much the average gains over the weights being trained
          training_metrics.push_back(
              EvaluateDepthFrame(validation.depth[i], predict(g_depth, shown[i]), z_max, validation.masks[i]));
        if (i >= 4) continue;
        tiles.push_back(shown[i]);
        tiles.push_back(ColorizeDepth(predicted, z_max));
        if (have_truth) {
          tiles.push_back(ColorizeDepth(validation.depth[i], z_max));
          tiles.push_back(ColorizeDepthError(predicted, validation.depth[i], z_max));
        }
      }
      if (have_truth) {
        report.validated = true;
        report.validation = SummarizeDepth(metrics);
        if (averaging)
          LogInfo(Cat("epoch ", epoch + 1, " validation RMSE: average ", report.validation.rmse_mean_mm,
                      " mm, weights being trained ", SummarizeDepth(training_metrics).rmse_mean_mm, " mm"));
      }
      char name[32];
      std::snprintf(name, sizeof(name), "epoch_%03d.png", epoch + 1);
      if (writes) WriteImage((out / "mosaics" / name).string(), TileImages(tiles, have_truth ? 4 : 2, 128));
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bar.Finish(report.validated ? Cat("G ", report.generator, ", validation RMSE ", report.validation.rmse_mean_mm,
                                      " mm, scale drift ", report.validation.scale_drift_mean)
                                : Cat("G ", report.generator));
    summary.epochs.push_back(report);
    if (!writes) continue;

    // The nets for their users (g_depth as the tracker loads it); then the checkpoint, which holds them again with
    // the optimisers, pools and counters: one file, the whole state a resume starts from. The log last.
    for (const CheckpointedNet& n : nets) SaveNet(*n.net, n.architecture, (out / n.file).string());
    // GAN training wanders from epoch to epoch: keep the G_depth that scored best on the held-out set too.
    if (report.validated && report.validation.rmse_mean_mm < best_rmse_mm) {
      best_rmse_mm = report.validation.rmse_mean_mm;
      SaveNet(*g_depth_shipped, options.g_depth.Describe(), (out / "g_depth_best.pt").string());
    }
    if (options.keep_epoch_weights) {
      fs::create_directories(out / "epochs");
      char name[32];
      std::snprintf(name, sizeof(name), "g_depth_%03d.pt", epoch + 1);
      SaveNet(*g_depth_shipped, options.g_depth.Describe(), (out / "epochs" / name).string());
    }
    torch::serialize::OutputArchive archive, g_archive, d_archive;
    for (const CheckpointedNet& n : nets) WriteNet(archive, "net/" + n.file, *n.net, n.architecture);
    g_adam.save(g_archive);
    d_adam.save(d_archive);
    archive.write("g_optimizer", g_archive);
    archive.write("d_optimizer", d_archive);
    SavePool(depth_pool, "depth_pool", archive);
    SavePool(image_pool, "image_pool", archive);
    archive.write("epoch_step", torch::tensor({int64_t(epoch + 1), step}));
    archive.write("best_rmse_mm", torch::tensor(best_rmse_mm, torch::kFloat64));
    SaveArchive(archive, checkpoint_path);
    WriteFileAtomically((out / "train_log.csv").string(), LogCsv(summary.epochs));
    WriteImage((out / "train_log.png").string(), PlotLog(summary.epochs));
  }
  return summary;
}

}  // namespace ddvnb
