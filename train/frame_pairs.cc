#include "train/frame_pairs.h"

#include <algorithm>

#include "core/se3.h"
#include "losses/inverse_warp.h"
#include "nets/tensor_image.h"

namespace ddvnb {

bool HasFramePairs(const std::vector<int64_t>& offsets) {
  for (size_t s = 0; s + 1 < offsets.size(); ++s)
    if (offsets[s + 1] - offsets[s] >= 2) return true;
  return false;
}

FramePair DrawFramePair(const std::vector<int64_t>& offsets, int max_gap, std::mt19937_64& rng) {
  TORCH_CHECK(HasFramePairs(offsets), "DrawFramePair: no sequence has two frames");
  std::uniform_int_distribution<int64_t> pick(0, offsets.back() - 1);
  std::uniform_int_distribution<int> gap(1, std::max(1, max_gap));
  while (true) {
    const int n = gap(rng);
    const int64_t index = pick(rng);
    const int s = int(std::upper_bound(offsets.begin(), offsets.end(), index) - offsets.begin()) - 1;
    const int current = int(index - offsets[s]);
    if (current >= n) return {s, current - n, current};
  }
}

VirtualPairBatch MakeVirtualPairBatch(const std::vector<DepthSequence>& sequences, const std::vector<FramePair>& pairs) {
  const int b = static_cast<int>(pairs.size());
  std::vector<cv::Mat1f> maps(2 * b);
  VirtualPairBatch batch;
  batch.prev_from_cur = torch::empty({b, 4, 4}, torch::kFloat64);
  std::vector<torch::Tensor> intrinsics;
  for (int i = 0; i < b; ++i) {
    const DepthSequence& s = sequences[pairs[i].sequence];
    maps[i] = s.depth[pairs[i].previous];
    maps[b + i] = s.depth[pairs[i].current];
    const Eigen::Matrix4d prev_from_cur =
        RelativePose(s.poses[pairs[i].previous].world_from_cam, s.poses[pairs[i].current].world_from_cam).matrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) batch.prev_from_cur[i][r][c] = prev_from_cur(r, c);
    intrinsics.push_back(IntrinsicsTensor(s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy));
  }
  batch.depth_mm = DepthToTensor(maps);
  batch.prev_from_cur = batch.prev_from_cur.to(torch::kFloat32);
  batch.K = torch::stack(intrinsics).to(torch::kFloat32);
  return batch;
}

}  // namespace ddvnb
