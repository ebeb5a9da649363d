#include "infer/start_eval.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "tests/infer/tracking_fixture.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

using testing::MemoryDepthSource;
using testing::TrackingCase;

TEST(StartEval, ScoresEachStartAgainstItsTruePoseAlongTheTracheaViewAndRoll) {
  const TrackingCase airway(1);
  const Branch& trachea = airway.tree.branches.front();
  // Two starts 40-30 mm above the carina, which a search on the true depth finds (a straight trachea alone does
  // not fix the position along it).
  const Trajectory starts = PlanStarts(airway.tree, PathOptions(), 2, trachea.Length() - 40, trachea.Length() - 30, 3);
  std::vector<cv::Mat1f> depth;
  for (const StampedPose& start : starts)
    depth.push_back(airway.renderer->RenderDepth(airway.camera, start.world_from_cam));
  MemoryDepthSource source(depth, airway.camera);
  // The frames are what start_roll "rings" (the default) looks at: here unlit, no rings seen, the depth's roll.
  const RecordedFrames frames(std::vector<cv::Mat3b>(2, cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0))));
  TrackerOptions options;
  options.registration.threads = 1;
  const StartEvalSummary found =
      EvaluateStarts(source, frames, starts, airway.tree, *airway.renderer, cv::Mat1b(), options, std::nullopt);
  ASSERT_EQ(found.starts.size(), 2u);
  EXPECT_EQ(found.Found(), 2) << found.BriefReport();
  EXPECT_EQ(found.RingsSeen(), 0);  // unlit frames
  const nlohmann::json report = nlohmann::json::parse(found.Json());
  EXPECT_EQ(report["rings_seen"].get<int>(), 0) << found.Json();
  ASSERT_EQ(report["each"].size(), 2u) << found.Json();
  EXPECT_FALSE(report["each"][1]["rings_seen"].get<bool>());
  EXPECT_EQ(report["each"][1]["position_error_mm"].get<double>(), found.starts[1].position_error_mm);
  for (const StartEvalSummary::Start& start : found.starts) EXPECT_GT(start.seconds, 0);

  // Against truth of the poses found, moved 2 mm down the trachea and rolled 20 deg about their optical axes: the
  // errors are those, exactly, and a 20-deg roll is not a found start.
  Trajectory moved;
  for (const StartEvalSummary::Start& start : found.starts) {
    StampedPose pose{0, start.world_from_cam};
    pose.world_from_cam.translation() += 2 * trachea.Direction();
    pose.world_from_cam.linear() =
        pose.world_from_cam.linear() * Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    moved.push_back(pose);
  }
  const StartEvalSummary scored =
      EvaluateStarts(source, frames, moved, airway.tree, *airway.renderer, cv::Mat1b(), options, std::nullopt);
  for (const StartEvalSummary::Start& start : scored.starts) {
    EXPECT_NEAR(start.position_error_mm, 2, 1e-9);
    EXPECT_NEAR(start.along_error_mm, -2, 1e-9);  // found 2 mm shallower than this truth
    EXPECT_NEAR(start.rotation_error_deg, 20, 1e-6);
    EXPECT_NEAR(start.roll_error_deg, 20, 1e-6);
    EXPECT_NEAR(start.view_error_deg, 0, 1e-6);
  }
  EXPECT_EQ(scored.Found(), 0);
  EXPECT_EQ(nlohmann::json::parse(scored.Json())["found_percent"].get<double>(), 0.0) << scored.Json();

  EXPECT_ERROR_MENTIONS(EvaluateStarts(source, frames, Trajectory(starts.begin(), starts.begin() + 1), airway.tree,
                                       *airway.renderer, cv::Mat1b(), options, std::nullopt),
                        "2 frames but 1 true poses");
  const RecordedFrames one_frame(std::vector<cv::Mat3b>{frames.Frame(0)});
  EXPECT_ERROR_MENTIONS(EvaluateStarts(source, one_frame, starts, airway.tree, *airway.renderer, cv::Mat1b(), options,
                                       std::nullopt),
                        "2 depth maps but 1 frames");
}

}  // namespace
}  // namespace ddvnb
