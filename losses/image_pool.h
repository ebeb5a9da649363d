#pragma once
// CycleGAN's history of generated images for the discriminators: with the pool full, each query image is swapped
// for a stored one with probability 1/2 (the stored slot takes the new image), so discriminators see older fakes.
#include <random>
#include <vector>

#include <torch/torch.h>

namespace ddvnb {

class ImagePool {
 public:
  explicit ImagePool(int capacity = 50, uint64_t seed = 0) : capacity_(capacity), rng_(seed) {}
  // (N,C,H,W) detached fakes -> (N,C,H,W) mixture of these and stored ones.
  torch::Tensor Query(const torch::Tensor& images);
  int size() const { return static_cast<int>(images_.size()); }
  // The stored images and the generator's state, for a resumed run that swaps the same images.
  void Save(torch::serialize::OutputArchive& archive) const;
  void Load(torch::serialize::InputArchive& archive);

 private:
  int capacity_;
  std::mt19937_64 rng_;
  std::vector<torch::Tensor> images_;
};

}  // namespace ddvnb
