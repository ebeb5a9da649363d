#pragma once
// Data-parallel training across processes, one a device, on the distributed engine LibTorch ships (c10d's
// ProcessGroupGloo: CPU tensors, and CUDA ones by copy). Launched as every PyTorch cluster user launches it: the
// environment variables RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR and MASTER_PORT (torchrun, Slurm wrappers,
// scripts/train-dist.sh). Each rank computes the gradient of its share of the global batch; one bucketed
// all-reduce a step makes every rank's gradient that of the mean loss over the whole batch, so N ranks of batch b
// take the steps one process of batch N b would. Rank 0 alone writes outputs.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

namespace ddvnb {

struct DistributedOptions {
  int rank = 0, world_size = 1, local_rank = 0;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  std::string backend = "gloo";  // gloo; nccl where LibTorch was built with it
  // A rank that waits longer than this for the others (one was killed, or hangs) stops with an error.
  double timeout_s = 300;
  void Check(const std::string& context = "distributed") const;
};

// From RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, MASTER_PORT (none set: one process) and the --dist-backend flag
// ("" = nccl on CUDA, gloo otherwise). Error naming the variable when one is malformed or only some are set.
DistributedOptions DistributedFromEnvironment(const std::string& backend, double timeout_s);

class DataParallel {
 public:
  // Joins the process group (waits up to timeout_s for every rank); one process joins nothing.
  explicit DataParallel(const DistributedOptions& options);
  ~DataParallel();
  DataParallel(const DataParallel&) = delete;
  DataParallel& operator=(const DataParallel&) = delete;

  int Rank() const { return options_.rank; }
  int WorldSize() const { return options_.world_size; }
  bool IsRoot() const { return options_.rank == 0; }
  // "rank R of N (gloo via MASTER:PORT)", or "one process".
  std::string Describe() const;

  // This rank's share [begin, end) of the global batch [begin, end): contiguous, in rank order, sizes within one.
  std::pair<int64_t, int64_t> Share(int64_t begin, int64_t end) const;
  // Rank 0's values of `tensors`, in place on every rank (the initial weights).
  void BroadcastFromRoot(const std::vector<torch::Tensor>& tensors);
  // Every parameter's gradient becomes sum over ranks (gradient x samples) / all ranks' samples: the gradient of the
  // mean loss over the global batch (a rank with no samples contributes none; an undefined gradient is zero). One
  // all-reduce per bucket of ~4 MB. Returns `losses` (this rank's means) averaged over the batch the same way.
  std::vector<double> AverageGradients(const std::vector<torch::Tensor>& parameters, int64_t samples,
                                       const std::vector<double>& losses);
  double AverageGradients(const std::vector<torch::Tensor>& parameters, int64_t samples, double loss) {
    return AverageGradients(parameters, samples, std::vector<double>{loss}).front();
  }
  // Every rank's parameters and buffers are rank 0's (the initial weights, or a checkpoint's).
  void BroadcastFromRoot(const torch::nn::Module& module);

 private:
  struct Group;
  DistributedOptions options_;
  std::unique_ptr<Group> group_;  // null for one process
};

}  // namespace ddvnb
