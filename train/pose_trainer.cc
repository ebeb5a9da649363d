#include "train/pose_trainer.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <sstream>

#include "core/atomic_file.h"
#include "core/curve_plot.h"
#include "core/folder_lock.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/se3.h"
#include "losses/pose_loss.h"
#include "nets/checkpoint.h"
#include "nets/depth_encoding.h"
#include "nets/device.h"
#include "nets/net_config.h"
#include "nets/tensor_image.h"
#include "nets/trained_models.h"
#include "train/depth_sequences.h"
#include "train/training_data.h"
#include "train/training_log.h"

namespace ddvnb {
namespace fs = std::filesystem;

void PoseTrainOptions::Check(const std::string& context) const {
  CheckOption(image_size >= 64 && image_size % 64 == 0, context, "image_size", "must be a multiple of 64", image_size);
  CheckOption(z_max_mm > 0 && z_max_mm < 655.35, context, "z_max_mm", "must be in (0, 655.35)", z_max_mm);
  CheckOption(epochs >= 1, context, "train.epochs", "must be >= 1", epochs);
  CheckOption(lr > 0, context, "train.lr", "must be > 0", lr);
  CheckOption(lr_decay > 0 && lr_decay <= 1, context, "train.lr_decay", "must be in (0, 1]", lr_decay);
  CheckOption(batch_size >= 1, context, "train.batch_size", "must be >= 1", batch_size);
  CheckOption(max_frame_gap >= 1, context, "train.max_frame_gap", "must be >= 1", max_frame_gap);
  CheckOption(rotation_weight >= 0, context, "train.rotation_weight", "must be >= 0", rotation_weight);
  CheckOption(pairs_per_epoch >= 0, context, "train.pairs_per_epoch", "must be >= 0", pairs_per_epoch);
  CheckOption(validation_fraction >= 0 && validation_fraction < 1, context, "train.validation_fraction",
              "must be in [0, 1)", validation_fraction);
}

PoseTrainOptions ReadPoseTrainOptions(const ConfigReader& config) {
  PoseTrainOptions o;
  config.Get<std::string>("profile", "");
  o.image_size = config.Get<int>("image_size");
  o.z_max_mm = config.Get<double>("z_max_mm");
  o.device = config.Get<std::string>("device", o.device);
  o.net = ReadPoseNetOptions(config.Section("pose_net"));
  const ConfigReader train = config.Section("train");
  o.epochs = train.Get<int>("epochs");
  o.lr = train.Get<double>("lr");
  o.lr_decay = train.Get<double>("lr_decay", o.lr_decay);
  o.batch_size = train.Get<int>("batch_size");
  o.seed = train.Get<int>("seed");
  o.max_frame_gap = train.Get<int>("max_frame_gap", o.max_frame_gap);
  o.rotation_weight = train.Get<double>("rotation_weight", o.rotation_weight);
  o.pairs_per_epoch = train.Get<int>("pairs_per_epoch", o.pairs_per_epoch);
  o.validation_fraction = train.Get<double>("validation_fraction", o.validation_fraction);
  config.CheckNoUnknownKeys();
  o.Check(config.source());
  return o;
}

namespace {
std::string ValidationReport(const PoseEpochReport& e) {
  return e.validated ? Cat("validation ", e.val_translation_mm, " mm / ", e.val_rotation_deg, " deg (frames 5 apart)")
                     : std::string("no validation (one sequence: none held out)");
}
}  // namespace

std::string PoseTrainSummary::BriefReport() const {
  if (epochs.empty()) return "pose training: no epochs run";
  const PoseEpochReport& last = epochs.back();
  return Cat("pose training: epoch ", last.epoch, ", step ", last.step, ", loss ", last.loss, ", ",
             ValidationReport(last));
}

namespace {

struct Pair {
  int sequence, a, b;
};

// A batch of pairs as normalised depth tensors and 6-vector targets a_from_b. True depth's misses (0) are z_max;
// a depth net's estimate is taken as it is (its 0 mm is the nearest wall it can say).
void MakeBatch(const std::vector<DepthSequence>& sequences, const std::vector<Pair>& pairs, size_t begin, size_t end,
               double z_max_mm, bool true_depth, torch::Device device, torch::Tensor* depth_a, torch::Tensor* depth_b,
               torch::Tensor* target) {
  const int n = static_cast<int>(end - begin);
  std::vector<cv::Mat1f> maps_a, maps_b;
  torch::Tensor t = torch::empty({n, 6}, torch::kFloat64);
  for (int i = 0; i < n; ++i) {
    const Pair& p = pairs[begin + i];
    const DepthSequence& s = sequences[p.sequence];
    maps_a.push_back(s.depth[p.a]);
    maps_b.push_back(s.depth[p.b]);
    const Vector6d v = VectorFromPose(RelativePose(s.poses[p.a].world_from_cam, s.poses[p.b].world_from_cam));
    for (int k = 0; k < 6; ++k) t[i][k] = v[k];
  }
  const torch::Tensor a = DepthToTensor(maps_a), b = DepthToTensor(maps_b);
  const auto normalize = [&](const torch::Tensor& d) {
    return true_depth ? NormalizeTrueDepth(d, z_max_mm) : NormalizeDepth(d, z_max_mm);
  };
  *depth_a = normalize(a).to(device);
  *depth_b = normalize(b).to(device);
  *target = t.to(torch::kFloat32).to(device);
}

constexpr const char* kLogHeader = "epoch,step,loss,val_translation_mm,val_rotation_deg,seconds";

// Without validation the val_ fields are empty, not 0 mm.
std::string LogCsv(const std::vector<PoseEpochReport>& epochs) {
  std::ostringstream out;
  out << kLogHeader << '\n';
  for (const PoseEpochReport& e : epochs) {
    out << e.epoch << ',' << e.step << ',' << e.loss << ',';
    if (e.validated) out << e.val_translation_mm << ',' << e.val_rotation_deg;
    else out << ',';
    out << ',' << e.seconds << '\n';
  }
  return out.str();
}

// The log of a run up to (and including) `last_epoch`, for a resumed run's summary.
std::vector<PoseEpochReport> ReadLog(const std::string& path, int last_epoch) {
  std::vector<PoseEpochReport> epochs;
  ReadTrainingLog(path, kLogHeader, "pose training log", [&](const std::vector<std::string>& f) {
    PoseEpochReport r;
    r.epoch = std::stoi(f[0]);
    r.step = std::stoll(f[1]);
    r.loss = std::stod(f[2]);
    r.validated = !f[3].empty();
    if (r.validated) r.val_translation_mm = std::stod(f[3]), r.val_rotation_deg = std::stod(f[4]);
    r.seconds = std::stod(f[5]);
    if (r.epoch <= last_epoch) epochs.push_back(r);
  });
  return epochs;
}

cv::Mat3b PlotLog(const std::vector<PoseEpochReport>& epochs) {
  CurveSeries loss{"training loss", {}, {}}, translation{"translation (mm)", {}, {}}, rotation{"rotation (deg)", {}, {}};
  for (const PoseEpochReport& e : epochs) {
    for (CurveSeries* s : {&loss, &translation, &rotation}) s->x.push_back(e.epoch);
    loss.y.push_back(e.loss);
    const double nan = std::numeric_limits<double>::quiet_NaN();  // a gap in the curve
    translation.y.push_back(e.validated ? e.val_translation_mm : nan);
    rotation.y.push_back(e.validated ? e.val_rotation_deg : nan);
  }
  return PlotCurves({{"pose loss", {loss}}, {"validation error, frames 5 apart", {translation, rotation}}}, "epoch");
}

}  // namespace

PoseTrainSummary TrainPoseNet(const ConfigReader& config, const PoseTrainRequest& request) {
  const PoseTrainOptions options = ReadPoseTrainOptions(config);
  const torch::Device device = DeviceOfRank(ResolveDevice(options.device, config.source()), options.device,
                                            request.distributed.local_rank);
  const std::string& out_dir = request.out_dir;
  const bool resume = request.resume;
  const std::string checkpoint_path = (fs::path(out_dir) / "checkpoint.pt").string();
  DataParallel parallel(request.distributed);
  if (parallel.WorldSize() > 1) LogInfo(Cat(parallel.Describe(), ": ddvnb-train pose"));
  CheckRunFolder(checkpoint_path, resume);
  // Held to the end by the rank that writes; taken first, so that a clash fails before any loading.
  std::optional<FolderLock> out_lock;
  if (parallel.IsRoot()) out_lock.emplace(out_dir, "ddvnb-train pose");
  if (resume) CheckResumedConfig((fs::path(out_dir) / "pose.yaml").string(), config);
  const bool estimated = !request.depth_net_dir.empty();
  const std::vector<DepthSequence> sequences =
      estimated ? LoadEstimatedDepthSequences(request.data_root, options.image_size,
                                              LoadTrainedDepthNet(request.depth_net_dir, options.image_size,
                                                                  options.z_max_mm),
                                              options.z_max_mm, device, request.threads)
                : LoadDepthSequences(request.data_root, options.image_size);

  // The last sequences are held out.
  const int held_out = sequences.size() >= 2
                           ? std::max(1, int(std::round(sequences.size() * options.validation_fraction)))
                           : 0;
  const int training = static_cast<int>(sequences.size()) - held_out;
  std::vector<Pair> validation;
  for (int s = training; s < static_cast<int>(sequences.size()); ++s)
    for (int a = 0; a + 5 < static_cast<int>(sequences[s].depth.size()); a += 5) validation.push_back({s, a, a + 5});
  int64_t training_frames = 0;
  for (int s = 0; s < training; ++s) training_frames += static_cast<int64_t>(sequences[s].depth.size());
  int64_t frames = 0;
  for (const DepthSequence& s : sequences) frames += static_cast<int64_t>(s.depth.size());
  std::vector<TrainingDataSource> sources = {{"data", request.data_root, frames}};
  if (estimated) sources.push_back({"depth_net", request.depth_net_dir, frames});
  if (parallel.IsRoot()) RecordTrainingData(out_dir, sources, resume);

  torch::manual_seed(options.seed);
  PoseNet net(options.net);
  net->to(device);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(options.lr));
  PoseTrainSummary summary;
  int64_t step = 0;
  int first_epoch = 0;
  if (resume) {
    torch::serialize::InputArchive archive;
    LoadArchive(archive, checkpoint_path);
    // The checkpoint holds the net of its epoch; a run from before that loads pose_net.pt.
    if (!ReadNet(archive, "net/pose_net.pt", *net, options.net.Describe(), checkpoint_path)) {
      LogWarning(Cat(checkpoint_path, ": holds no pose_net.pt (a run from before checkpoints held their net); ",
                     "resuming from pose_net.pt"));
      LoadNet(*net, options.net.Describe(), (fs::path(out_dir) / "pose_net.pt").string());
    }
    torch::serialize::InputArchive optimizer_archive;
    archive.read("optimizer", optimizer_archive);
    adam.load(optimizer_archive);
    net->to(device);  // loaded to the CPU; the run may be on CUDA
    MoveAdamState(adam, device);
    torch::Tensor state;
    archive.read("epoch_step", state);
    first_epoch = int(state[0].item<int64_t>());
    step = state[1].item<int64_t>();
    summary.epochs = ReadLog((fs::path(out_dir) / "train_log.csv").string(), first_epoch);
    if (parallel.IsRoot()) WriteImage((fs::path(out_dir) / "train_log.png").string(), PlotLog(summary.epochs));
    LogInfo(Cat("resuming pose training at epoch ", first_epoch + 1, ", step ", step));
  }
  // Every rank starts from rank 0's weights (a fresh run's seeds agree; this makes sure).
  parallel.BroadcastFromRoot(net->parameters());
  if (parallel.IsRoot()) config.SaveEffective((fs::path(out_dir) / "pose.yaml").string());
  LogInfo(Cat("pose training on ", device.str(), " (device ", options.device, "), ", parallel.Describe()));

  for (int epoch = first_epoch; epoch < options.epochs; ++epoch) {
    const auto start = std::chrono::steady_clock::now();
    // The epoch's pairs come from a generator seeded by (seed, epoch): a resumed run draws the same ones.
    std::mt19937_64 rng(uint64_t(options.seed) * 1000003 + uint64_t(epoch));
    const int64_t pair_count = options.pairs_per_epoch > 0 ? options.pairs_per_epoch : training_frames;
    std::vector<Pair> pairs;
    std::uniform_int_distribution<int> pick_sequence(0, training - 1);
    while (static_cast<int64_t>(pairs.size()) < pair_count) {
      const int s = pick_sequence(rng);
      const int n = static_cast<int>(sequences[s].depth.size());
      if (n < 2) continue;
      const int a = std::uniform_int_distribution<int>(0, n - 1)(rng);
      const int gap = std::uniform_int_distribution<int>(1, options.max_frame_gap)(rng) * (rng() % 2 ? 1 : -1);
      const int b = std::clamp(a + gap, 0, n - 1);
      if (b != a) pairs.push_back({s, a, b});
    }
    static_cast<torch::optim::AdamOptions&>(adam.param_groups()[0].options())
        .lr(options.lr * std::pow(options.lr_decay, epoch));
    net->train();
    ProgressBar bar(Cat(parallel.WorldSize() > 1 ? Cat("rank ", parallel.Rank(), ": ") : "", "pose epoch ", epoch + 1,
                        "/", options.epochs),
                    static_cast<int64_t>(pairs.size()), "pair");
    double loss_sum = 0;
    int batches = 0;
    // A global batch of batch_size pairs a rank; each rank takes its share of it (all of it, alone).
    const size_t global_batch = size_t(options.batch_size) * parallel.WorldSize();
    for (size_t begin = 0; begin < pairs.size(); begin += global_batch) {
      const size_t end = std::min(pairs.size(), begin + global_batch);
      const auto [mine_begin, mine_end] = parallel.Share(begin, end);
      adam.zero_grad();
      double loss = 0;
      if (mine_end > mine_begin) {
        torch::Tensor a, b, target;
        MakeBatch(sequences, pairs, mine_begin, mine_end, options.z_max_mm, !estimated, device, &a, &b, &target);
        const torch::Tensor batch_loss = PoseLoss(net->forward(a, b), target, options.rotation_weight);
        batch_loss.backward();
        loss = batch_loss.item<double>();
      }
      loss = parallel.AverageGradients(net->parameters(), mine_end - mine_begin, loss);
      adam.step();
      ++step;
      loss_sum += loss;
      ++batches;
      bar.Update(static_cast<int64_t>(end), Cat("loss ", loss_sum / batches));
    }
    PoseEpochReport report;
    report.epoch = epoch + 1;
    report.step = step;
    report.loss = loss_sum / std::max(1, batches);
    if (!validation.empty()) {  // on every rank: the others would wait for rank 0's anyway
      torch::NoGradGuard no_grad;
      net->eval();
      double translation = 0, rotation = 0;
      for (size_t begin = 0; begin < validation.size(); begin += 16) {
        const size_t end = std::min(validation.size(), begin + 16);
        torch::Tensor a, b, target;
        MakeBatch(sequences, validation, begin, end, options.z_max_mm, !estimated, device, &a, &b, &target);
        const torch::Tensor predicted = net->forward(a, b).to(torch::kCPU).to(torch::kFloat64);
        const torch::Tensor truth = target.to(torch::kCPU).to(torch::kFloat64);
        for (int64_t i = 0; i < predicted.size(0); ++i) {
          Vector6d p, t;
          for (int k = 0; k < 6; ++k) p[k] = predicted[i][k].item<double>(), t[k] = truth[i][k].item<double>();
          const Eigen::Isometry3d pp = PoseFromVector(p), tt = PoseFromVector(t);
          translation += (pp.translation() - tt.translation()).norm();
          rotation += RotationAngle(pp.linear(), tt.linear()) * 180 / M_PI;
        }
      }
      report.val_translation_mm = translation / validation.size();
      report.val_rotation_deg = rotation / validation.size();
      report.validated = true;
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bar.Finish(Cat("loss ", report.loss, ", ", ValidationReport(report)));
    summary.epochs.push_back(report);
    if (!parallel.IsRoot()) continue;

    // Checkpoint: the net (as the tracker loads it), then optimiser and counters; the log last.
    SaveNet(*net, options.net.Describe(), (fs::path(out_dir) / "pose_net.pt").string());
    torch::serialize::OutputArchive archive, optimizer_archive;
    WriteNet(archive, "net/pose_net.pt", *net, options.net.Describe());
    adam.save(optimizer_archive);
    archive.write("optimizer", optimizer_archive);
    archive.write("epoch_step", torch::tensor({int64_t(epoch + 1), step}));
    SaveArchive(archive, checkpoint_path);
    WriteFileAtomically((fs::path(out_dir) / "train_log.csv").string(), LogCsv(summary.epochs));
    WriteImage((fs::path(out_dir) / "train_log.png").string(), PlotLog(summary.epochs));
  }
  return summary;
}

}  // namespace ddvnb
