#pragma once
// Saving and loading a net with the architecture it was built with. The archive records the architecture text
// (options' Describe()); loading into a net of another architecture is a clear error naming the file and both
// architectures, never a crash or a silently wrong net. Writes are atomic.
#include <string>

#include <torch/torch.h>

namespace ddvnb {

void SaveNet(torch::nn::Module& net, const std::string& architecture, const std::string& path);
void LoadNet(torch::nn::Module& net, const std::string& architecture, const std::string& path);
// The architecture recorded in a checkpoint.
std::string CheckpointArchitecture(const std::string& path);

// A net inside a larger archive under `key`, with its architecture: a trainer's checkpoint.pt holds its nets so
// that one file, written by one rename, is the whole state a resume starts from (nets written one file after
// another could be of epoch e + 1 beside an optimiser of epoch e). ReadNet returns false when `key` is absent.
void WriteNet(torch::serialize::OutputArchive& archive, const std::string& key, torch::nn::Module& net,
              const std::string& architecture);
bool ReadNet(torch::serialize::InputArchive& archive, const std::string& key, torch::nn::Module& net,
             const std::string& architecture, const std::string& path);

// Checkpoints load to the CPU (LoadArchive): after a resume, the nets (to()) and their optimiser's state go to the
// run's device, which may not be the one that wrote them.
void MoveAdamState(torch::optim::Adam& adam, torch::Device device);

// Throws Error naming the path unless `bytes` are a zip archive (LibTorch's format) whose every record is whole and
// matches the CRC-32 the archive recorded when it was written. LoadArchive checks every checkpoint so.
void VerifyArchiveChecksums(const std::string& bytes, const std::string& path);

// Writes/reads extra tensors and strings beside a net (optimiser state, step, config) under one archive.
void SaveArchive(torch::serialize::OutputArchive& archive, const std::string& path);
void LoadArchive(torch::serialize::InputArchive& archive, const std::string& path);

}  // namespace ddvnb
