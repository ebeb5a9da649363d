#pragma once
// The pairs of frames (t - n, t) the trainers learn from: n drawn in [1, max_gap], t uniformly over the frames of
// every sequence that have a frame n before them, so that no frame is drawn more often than another.
#include <cstdint>
#include <random>
#include <vector>

#include <torch/torch.h>

#include "train/depth_sequences.h"

namespace ddvnb {

struct FramePair {
  int sequence = 0, previous = 0, current = 0;  // frames t - n and t of one sequence
};

// Whether any sequence of these cumulative frame counts (0, n_0, n_0 + n_1, ...) has two frames, a pair.
bool HasFramePairs(const std::vector<int64_t>& offsets);

// Draws are uniform over every valid pair of a gap drawn uniformly (a draw that falls before its gap is drawn
// again). Needs HasFramePairs(offsets).
FramePair DrawFramePair(const std::vector<int64_t>& offsets, int max_gap, std::mt19937_64& rng);

// A batch of virtual pairs as L_rec_x^ takes them, on the CPU.
struct VirtualPairBatch {
  torch::Tensor depth_mm;       // (2b,1,S,S) true depth, previous frames then current ones (0: no surface)
  torch::Tensor prev_from_cur;  // (b,4,4) from the two true poses
  torch::Tensor K;              // (b,3,3) each pair's sequence camera at the profile's size
};
VirtualPairBatch MakeVirtualPairBatch(const std::vector<DepthSequence>& sequences, const std::vector<FramePair>& pairs);

}  // namespace ddvnb
