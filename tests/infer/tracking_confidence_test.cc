#include "infer/tracking_confidence.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "core/config.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// The closed form: q = (NCC + guess NCC / 2) / 1.5 gives 0 at ncc_low and 1 at ncc_high, log(1 - q) linear between.
TEST(TrackingConfidence, IsLinearInTheLogOfTheMissBetweenItsAnchors) {
  const ConfidenceOptions options;  // 0.9 .. 0.995
  ConfidenceEvidence evidence;
  evidence.ncc = evidence.guess_ncc = options.ncc_high;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 1, 1e-12);
  evidence.ncc = evidence.guess_ncc = options.ncc_low;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 0, 1e-12);
  // Halfway on the log scale: 1 - q the geometric mean of the anchors' misses.
  const double half = 1 - std::sqrt((1 - options.ncc_low) * (1 - options.ncc_high));
  evidence.ncc = evidence.guess_ncc = half;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 0.5, 1e-9);
  // The guess weighs half the optimum's: q unchanged when one goes down by twice what the other goes up.
  evidence.ncc = half + 0.002;
  evidence.guess_ncc = half - 0.004;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 0.5, 1e-9);
  // Clamped beyond the anchors.
  evidence.ncc = evidence.guess_ncc = 1;
  EXPECT_EQ(TrackingConfidence(evidence, options), 1);
  evidence.ncc = evidence.guess_ncc = 0.2;
  EXPECT_EQ(TrackingConfidence(evidence, options), 0);
}

TEST(TrackingConfidence, FallsWithoutRegistrationAfterLeavingTheLumenAndIsZeroWhenLost) {
  ConfidenceOptions options;
  options.half_life_frames = 40;
  options.outside_frames = 10;
  ConfidenceEvidence evidence;  // a perfect match
  evidence.frames_since_registration = 40;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 0.5, 1e-12);
  evidence.frames_since_registration = 80;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 0.25, 1e-12);
  evidence.frames_since_registration = 0;
  evidence.frames_since_outside = 9;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 0.5, 1e-12);
  evidence.frames_since_outside = 10;
  EXPECT_NEAR(TrackingConfidence(evidence, options), 1, 1e-12);
  evidence.lost = true;
  EXPECT_EQ(TrackingConfidence(evidence, options), 0);
}

TEST(TrackingConfidence, OptionsAreReadAndCheckedWithTheirNames) {
  testing::TempDir dir;
  const std::string path = dir.Path("track.yaml");
  std::ofstream(path) << "confidence:\n  ncc: [0.9, 0.99]\n  half_life_frames: 60\n";
  const ConfidenceOptions options = ReadConfidenceOptions(ConfigReader::FromFile(path).Section("confidence"));
  EXPECT_EQ(options.ncc_low, 0.9);
  EXPECT_EQ(options.ncc_high, 0.99);
  EXPECT_EQ(options.half_life_frames, 60);
  std::ofstream(path) << "confidence:\n  ncc: [0.99, 0.9]\n";
  EXPECT_ERROR_MENTIONS(ReadConfidenceOptions(ConfigReader::FromFile(path).Section("confidence")), path, "ncc");
  std::ofstream(path) << "confidence:\n  half_life_frames: 0\n";
  EXPECT_ERROR_MENTIONS(ReadConfidenceOptions(ConfigReader::FromFile(path).Section("confidence")), path,
                        "half_life_frames");
}

}  // namespace
}  // namespace ddvnb
