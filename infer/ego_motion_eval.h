#pragma once
// How well an ego-motion source follows a sequence, apart from registration: loops of m frames, each begun at the
// true pose of its reference with the airway model's depth rendered there (what F+R gives the flow,
// ego_reference_depth: model, where the tracker is right), scored at the loop's end against the true relative
// pose. A whole procedure's ATE turns on single stretches (docs/tuning.md); this error does not, so it tells
// small changes to the flow (`ddvnb-infer ego-eval`) apart where tracking cannot.
#include <functional>
#include <string>

#include "core/trajectory_io.h"
#include "infer/tracker.h"
#include "sim/depth_renderer.h"

namespace ddvnb {

// Loops whose true motion is shorter are not scored: their relative error is the noise over nothing.
constexpr double kMinScoredLoopMotionMm = 0.5;

struct EgoMotionEvalSummary {
  // Of the loops scored: forwards and backwards together.
  int loops = 0;
  double motion_mm = 0;       // their true motion, summed
  double error_mm = 0;        // |t_est - t_true| at their ends, summed
  double median_relative_error = 0;  // median of |t_est - t_true| / |t_true|
  // Median of t_est . t_true / |t_true|^2: 1 follows the motion, < 1 falls short of it (a coded video's flow).
  double median_along = 0;
  double mean_rotation_error_deg = 0;
  // The same sums over the loops that move the scope forwards along its optical axis (insertion, as a scope looks
  // while it is pushed in) and backwards (withdrawal, still looking ahead): the texture streams out or in.
  struct Direction {
    int loops = 0;
    double motion_mm = 0, error_mm = 0;
    void Add(double loop_motion_mm, double loop_error_mm);
  } forwards, backwards;
  std::string BriefReport() const;
  std::string Json() const;
};

// For a source that asks for no frame's depth (the flow without a fallback): an Error if one is asked for.
class NoDepthSource : public DepthSource {
 public:
  NoDepthSource(int frames, const Camera& camera) : frames_(frames), camera_(camera) {}
  int Frames() const override { return frames_; }
  cv::Mat1f Depth(int index) override;
  const Camera& DepthCamera() const override { return camera_; }

 private:
  int frames_;
  Camera camera_;
};

// The whole loops of `loop_frames` frames from frame 0 among `frames`; `truth` world_from_cam of every frame;
// `depth` is handed to the source (which asks for a frame's depth only where it needs one). `on_loop(done, total)`
// reports progress; may be empty.
EgoMotionEvalSummary EvaluateEgoMotion(EgoMotionSource& ego, DepthSource& depth, const Trajectory& truth, int frames,
                                       const DepthRenderer& renderer, const Camera& depth_camera, int loop_frames,
                                       const std::function<void(int, int)>& on_loop = {});

}  // namespace ddvnb
