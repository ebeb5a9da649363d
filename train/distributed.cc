#include "train/distributed.h"

#include <chrono>
#include <cmath>
#include <cstdlib>

// Debian's LibTorch (and the official builds) are built with Gloo; its c10d header is guarded by the build's macro.
#ifndef USE_C10D_GLOO
#define USE_C10D_GLOO 1
#endif
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "core/config.h"
#include "core/error.h"

namespace ddvnb {
namespace {

// Gradients go in flat buffers of at most this many floats (4 MB): few calls, none too large to hold twice.
constexpr int64_t kBucketFloats = int64_t(1) << 20;

// c10d's messages run over several lines with a backtrace: the first line, in ours.
std::string FirstLine(const std::exception& e) {
  const std::string what = e.what();
  return what.substr(0, what.find('\n'));
}

const char* Variable(const char* name) {
  const char* value = std::getenv(name);
  return value && *value ? value : nullptr;
}

int IntVariable(const char* name, int fallback) {
  const char* value = Variable(name);
  if (!value) return fallback;
  char* end = nullptr;
  const long parsed = std::strtol(value, &end, 10);
  if (end == value || *end != '\0' || parsed < 0 || parsed > 65535)
    throw Error(Cat("environment ", name, "='", value, "': not a non-negative integer"));
  return static_cast<int>(parsed);
}

}  // namespace

struct DataParallel::Group {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

void DistributedOptions::Check(const std::string& context) const {
  CheckOption(world_size >= 1, context, "WORLD_SIZE", "must be >= 1", world_size);
  CheckOption(rank >= 0 && rank < world_size, context, "RANK", Cat("must be in [0, WORLD_SIZE = ", world_size, ")"),
              rank);
  CheckOption(master_port >= 1 && master_port <= 65535, context, "MASTER_PORT", "must be in [1, 65535]", master_port);
  CheckOption(backend == "gloo" || backend == "nccl", context, "--dist-backend", "must be gloo or nccl", backend);
  CheckOption(timeout_s > 0 && std::isfinite(timeout_s), context, "--dist-timeout", "must be > 0 s", timeout_s);
}

DistributedOptions DistributedFromEnvironment(const std::string& backend, double timeout_s) {
  DistributedOptions o;
  o.timeout_s = timeout_s;
  o.backend = backend.empty() ? (torch::cuda::is_available() ? "nccl" : "gloo") : backend;
  const bool any = Variable("RANK") || Variable("WORLD_SIZE");
  if (any && !(Variable("RANK") && Variable("WORLD_SIZE")))
    throw Error("environment: RANK and WORLD_SIZE go together (a distributed launch sets both)");
  o.rank = IntVariable("RANK", 0);
  o.world_size = IntVariable("WORLD_SIZE", 1);
  o.local_rank = IntVariable("LOCAL_RANK", o.rank);
  if (const char* addr = Variable("MASTER_ADDR")) o.master_addr = addr;
  o.master_port = IntVariable("MASTER_PORT", o.master_port);
  if (o.world_size > 1 && !(Variable("MASTER_ADDR") && Variable("MASTER_PORT")))
    throw Error("environment: WORLD_SIZE > 1 needs MASTER_ADDR and MASTER_PORT (rank 0's host and a free port)");
  o.Check("environment");
  return o;
}

DataParallel::DataParallel(const DistributedOptions& options) : options_(options) {
  options_.Check();
  if (options_.world_size == 1) return;
  if (options_.backend != "gloo")
    throw Error(Cat("--dist-backend ", options_.backend, ": this build runs gloo (NCCL needs a CUDA LibTorch built "
                    "with it); use --dist-backend gloo"));
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(options_.timeout_s * 1000));
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = static_cast<std::uint16_t>(options_.master_port);
    store_options.isServer = options_.rank == 0;
    store_options.numWorkers = options_.world_size;
    store_options.timeout = timeout;
    group_ = std::make_unique<Group>();
    group_->store = c10::make_intrusive<c10d::TCPStore>(options_.master_addr, store_options);
    auto gloo = c10d::ProcessGroupGloo::Options::create(timeout);
    // The network the ranks talk over: GLOO_SOCKET_IFNAME's interface (as PyTorch reads it), the loopback for a
    // master on this machine, else the one this host's name resolves to.
    const std::string& master = options_.master_addr;
    if (const char* interface = Variable("GLOO_SOCKET_IFNAME"))
      gloo->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(interface));
    else if (master == "localhost" || master.rfind("127.", 0) == 0)
      gloo->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    else
      gloo->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    group_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(group_->store, options_.rank, options_.world_size, gloo);
  } catch (const std::exception& e) {
    throw Error(Cat("distributed: ", Describe(), ": cannot join the others (", FirstLine(e), ")"));
  }
}

DataParallel::~DataParallel() = default;

std::string DataParallel::Describe() const {
  if (options_.world_size == 1) return "one process";
  return Cat("rank ", options_.rank, " of ", options_.world_size, " (", options_.backend, " via ",
             options_.master_addr, ":", options_.master_port, ")");
}

std::pair<int64_t, int64_t> DataParallel::Share(int64_t begin, int64_t end) const {
  const int64_t n = end - begin, world = options_.world_size, rank = options_.rank;
  return {begin + n * rank / world, begin + n * (rank + 1) / world};
}

void DataParallel::BroadcastFromRoot(const std::vector<torch::Tensor>& tensors) {
  if (!group_) return;
  torch::NoGradGuard no_grad;
  try {
    for (const torch::Tensor& tensor : tensors) {
      std::vector<at::Tensor> one = {tensor.detach().to(torch::kCPU).contiguous()};
      group_->group->broadcast(one)->wait();
      tensor.detach().copy_(one[0]);
    }
  } catch (const std::exception& e) {
    throw Error(Cat("distributed: ", Describe(), ": broadcast failed (", FirstLine(e), ")"));
  }
}

void DataParallel::BroadcastFromRoot(const torch::nn::Module& module) {
  std::vector<torch::Tensor> tensors = module.parameters();
  for (const torch::Tensor& buffer : module.buffers()) tensors.push_back(buffer);
  BroadcastFromRoot(tensors);
}

std::vector<double> DataParallel::AverageGradients(const std::vector<torch::Tensor>& parameters, int64_t samples,
                                                   const std::vector<double>& losses) {
  if (!group_) return losses;
  torch::NoGradGuard no_grad;
  // Buckets of consecutive parameters; the last bucket also carries (samples, losses x samples).
  std::vector<std::vector<size_t>> buckets(1);
  int64_t filled = 0;
  for (size_t k = 0; k < parameters.size(); ++k) {
    const int64_t n = parameters[k].numel();
    if (filled > 0 && filled + n > kBucketFloats) buckets.emplace_back(), filled = 0;
    buckets.back().push_back(k);
    filled += n;
  }
  double total_samples = 0;
  std::vector<double> loss_sums(losses.size());
  const int64_t extra = 1 + static_cast<int64_t>(losses.size());
  try {
    for (size_t b = 0; b < buckets.size(); ++b) {
      std::vector<torch::Tensor> pieces;
      for (const size_t k : buckets[b]) {
        const torch::Tensor& p = parameters[k];
        const torch::Tensor grad = p.grad().defined() ? p.grad() : torch::zeros_like(p);
        pieces.push_back(grad.detach().to(torch::kCPU, torch::kFloat32).reshape({-1}) * float(samples));
      }
      if (b + 1 == buckets.size()) {
        std::vector<float> counts = {float(samples)};
        for (const double loss : losses) counts.push_back(float(loss * samples));
        pieces.push_back(torch::tensor(counts, torch::kFloat32));
      }
      std::vector<at::Tensor> flat = {torch::cat(pieces)};
      group_->group->allreduce(flat)->wait();
      const torch::Tensor& sum = flat[0];
      if (b + 1 == buckets.size()) {
        const int64_t at = sum.size(0) - extra;
        total_samples = sum[at].item<double>();
        for (size_t k = 0; k < losses.size(); ++k) loss_sums[k] = sum[at + 1 + int64_t(k)].item<double>();
      }
      // The summed gradients back in place; divided by all ranks' samples below, once the last bucket has told them.
      int64_t offset = 0;
      for (const size_t k : buckets[b]) {
        torch::Tensor p = parameters[k];
        const int64_t n = p.numel();
        torch::Tensor summed = sum.slice(0, offset, offset + n).view(p.sizes()).to(p.device(), p.scalar_type());
        if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
        p.mutable_grad().copy_(summed);
        offset += n;
      }
    }
  } catch (const std::exception& e) {
    throw Error(Cat("distributed: ", Describe(), ": the all-reduce failed, a rank stopped or hangs (", FirstLine(e),
                    ")"));
  }
  if (!(total_samples > 0)) throw Error(Cat("distributed: ", Describe(), ": a step with no samples on any rank"));
  for (const torch::Tensor& p : parameters) p.mutable_grad().div_(total_samples);
  for (double& sum : loss_sums) sum /= total_samples;
  return loss_sums;
}

}  // namespace ddvnb
