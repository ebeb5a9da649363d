#include "losses/image_pool.h"

#include <sstream>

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

void ImagePool::Save(torch::serialize::OutputArchive& archive) const {
  std::ostringstream state;
  state << rng_;
  const std::string text = state.str();
  archive.write("rng", torch::from_blob(const_cast<char*>(text.data()), {int64_t(text.size())}, torch::kUInt8).clone());
  archive.write("count", torch::tensor(int64_t(images_.size())));
  if (!images_.empty()) archive.write("images", torch::stack(images_, 0));
}

void ImagePool::Load(torch::serialize::InputArchive& archive) {
  torch::Tensor rng, count, images;
  archive.read("rng", rng);
  archive.read("count", count);
  std::istringstream state(std::string(static_cast<const char*>(rng.data_ptr()), size_t(rng.numel())));
  state >> rng_;
  images_.clear();
  if (count.item<int64_t>() == 0) return;
  archive.read("images", images);
  for (int64_t i = 0; i < images.size(0); ++i) images_.push_back(images[i].clone());
}

}  // namespace ddvnb
