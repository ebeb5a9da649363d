#include "nets/correlation.h"

#include "core/error.h"

namespace ddvnb {

void CorrelationOptions::Check() const {
  CheckOption(max_displacement >= 0, "correlation", "max_displacement", "must be >= 0", max_displacement);
  CheckOption(stride >= 1 && (max_displacement == 0 || max_displacement % stride == 0), "correlation", "stride",
              "must be >= 1 and divide max_displacement", stride);
}

CorrelationImpl::CorrelationImpl(CorrelationOptions options) : options_(options) { options_.Check(); }

torch::Tensor CorrelationImpl::forward(const torch::Tensor& a, const torch::Tensor& b) {
  TORCH_CHECK(a.dim() == 4 && a.sizes() == b.sizes(), "correlation expects two (N,C,H,W) of one shape, got ",
              a.sizes(), " and ", b.sizes());
  const int64_t h = a.size(2), w = a.size(3), d = options_.max_displacement;
  const torch::Tensor padded = torch::constant_pad_nd(b, {d, d, d, d});
  std::vector<torch::Tensor> planes;
  planes.reserve(options_.OutputChannels());
  for (int64_t dy = -d; dy <= d; dy += options_.stride)
    for (int64_t dx = -d; dx <= d; dx += options_.stride)
      planes.push_back((a * padded.slice(2, d + dy, d + dy + h).slice(3, d + dx, d + dx + w)).mean(1));
  return torch::stack(planes, 1);
}

}  // namespace ddvnb
