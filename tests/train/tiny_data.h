#pragma once
// Tiny simulated datasets and configs for the trainers' tests (configs/sim/tiny.yaml airways at 64x64), and a
// comparison of what they trained.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/config.h"
#include "sim/dataset_builder.h"
#include "tests/test_util.h"

namespace ddvnb::testing {

inline const std::string kConfigs = std::string(DDVNB_SOURCE_DIR) + "/configs/";

// `frames` frames in each of `sequences` sequences of one airway, under DIR/NAME.
inline std::string TinyDataset(const TempDir& dir, int frames, int sequences, bool rgb = false,
                               const std::string& name = "data") {
  const ConfigReader config = ConfigReader::FromFile(
      kConfigs + "sim/tiny.yaml", {Cat("path.frames=", frames), Cat("dataset.sequences_per_case=", sequences),
                                   Cat("dataset.rgb=", rgb ? "true" : "false")});
  BuildDataset(ReadDatasetOptions(config), dir.Path(name), config.EffectiveYaml(), 1);
  return dir.Path(name);
}

// A profile config (e.g. "lite/pose.yaml") on the CPU with extra overrides.
inline ConfigReader ProfileConfig(const std::string& profile, std::vector<std::string> overrides) {
  overrides.push_back("device=cpu");
  return ConfigReader::FromFile(kConfigs + profile, overrides);
}

// Whether two nets hold the same parameters, bit for bit; names the first that differs.
inline ::testing::AssertionResult SameParameters(const torch::nn::Module& a, const torch::nn::Module& b) {
  const auto pa = a.parameters(), pb = b.parameters();
  if (pa.size() != pb.size()) return ::testing::AssertionFailure() << pa.size() << " parameters against " << pb.size();
  for (size_t i = 0; i < pa.size(); ++i)
    if (!torch::equal(pa[i], pb[i])) return ::testing::AssertionFailure() << "parameter " << i << " differs";
  return ::testing::AssertionSuccess();
}

}  // namespace ddvnb::testing
