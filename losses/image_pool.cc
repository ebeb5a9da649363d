#include "losses/image_pool.h"

namespace ddvnb {

torch::Tensor ImagePool::Query(const torch::Tensor& images) {
  if (capacity_ <= 0) return images.detach();
  std::vector<torch::Tensor> out;
  for (int64_t i = 0; i < images.size(0); ++i) {
    const torch::Tensor image = images[i].detach().clone();
    if (size() < capacity_) {
      images_.push_back(image);
      out.push_back(image);
    } else if (std::uniform_real_distribution<double>(0, 1)(rng_) < 0.5) {
      const size_t slot = std::uniform_int_distribution<size_t>(0, images_.size() - 1)(rng_);
      out.push_back(images_[slot]);
      images_[slot] = image;
    } else {
      out.push_back(image);
    }
  }
  return torch::stack(out, 0);
}

}  // namespace ddvnb
