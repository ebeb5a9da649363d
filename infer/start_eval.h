#pragma once
// How well the tracker's automatic start finds the scope: every frame of a sequence of independent starts
// (`ddvnb-sim path --starts`: first poses anywhere in the upper trachea) is started from on its own, as a video
// without a first pose is (the depth of the frame, then StartAtTrachea), and scored against its true pose. The goal
// for a patient's CT: >= 95 % within 3 mm and 10 deg, in <= 2 s each (`ddvnb-infer start-eval`).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/frame_store.h"
#include "core/trajectory_io.h"
#include "infer/tracker.h"
#include "sim/airway_tree.h"
#include "sim/depth_renderer.h"

namespace ddvnb {

// The goal's bounds: a start within both is a found one.
constexpr double kStartFoundMm = 3, kStartFoundDeg = 10;

struct StartEvalSummary {
  struct Start {
    Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();  // where the start was found
    double position_error_mm = 0, rotation_error_deg = 0;
    // The rotation error split: where the optical axis points, and the roll about it (which depth sees in a round
    // trachea only by the carina far ahead).
    double view_error_deg = 0, roll_error_deg = 0;
    // Of the position error, the part along the trachea's axis: > 0 found deeper than the scope is.
    double along_error_mm = 0;
    double ncc = 0;
    bool rings_seen = false;  // the frame's rings told the roll (search.start_roll "rings")
    double seconds = 0;  // the frame's depth and the search
  };
  std::vector<Start> starts;
  int Found() const;  // within kStartFoundMm and kStartFoundDeg
  int RingsSeen() const;
  std::string BriefReport() const;
  std::string Json() const;
};

// Frame i of `depth` is started from on its own and scored against truth[i]; `frames` are the prepared frames, one
// a start, at the depth camera's size (StartAtTrachea's `frame`); `mask` is the scope mask at that size (optional);
// `start_depth_mm` as StartAtTrachea takes it. `on_start(done, total)` reports progress.
StartEvalSummary EvaluateStarts(DepthSource& depth, const FrameStore& frames, const Trajectory& truth,
                                const AirwayTree& tree, const DepthRenderer& renderer, const cv::Mat1b& mask,
                                const TrackerOptions& options, std::optional<double> start_depth_mm,
                                const std::function<void(int, int)>& on_start = {});

}  // namespace ddvnb
