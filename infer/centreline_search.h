#pragma once
// Finding the scope from the airway's centreline, where the tracker has no pose to start from (the first frame
// without --init-pose) or has lost it: candidate poses on stretches of the branches' axes (every step_mm, looking
// down the branch, as a scope looks also while it is withdrawn, at `rolls` rolls) are scored by NCC minus the mean
// absolute depth difference (NCC alone cannot tell positions along a straight tube apart); the best few are
// registered with a wide search box and the same absolute term, and the best registration wins.
// Depth does not see roll in a round tube, so the search can be given the pose the tracker believed in: the
// candidates' rolls then start from its roll, and a candidate is ranked down by prior_margin x (its angle from the
// prior / 180 deg); a bifurcation, which does see roll, still overrides it. Nor does depth tell places along a
// straight tube apart well: a candidate is also ranked down by position_margin x (its distance from the prior's
// position / 10 mm), so that of poses that match alike the search keeps the one nearest to where the scope was
// believed to be (a search 25 mm along the main bronchus, at NCC 0.975 against 0.91, lost the demo at m 12).
#include <optional>
#include <string>
#include <vector>

#include "infer/registration.h"
#include "sim/airway_tree.h"

namespace ddvnb {

struct CentrelineSearchOptions {
  double step_mm = 5;  // between candidate positions along an axis
  int rolls = 12;
  int refine = 3;      // candidates that get a full registration
  // A refinement whose optimum lies on its search box goes on from there, up to this many times (the box stopped
  // it a step or more along the tube from where NCC peaks).
  int hops = 0;
  // Whether the candidates are also scored by their mean absolute depth difference, and refined with at least
  // registration's absolute term at 1. Off, they are scored by NCC alone, in registration's compared space: a
  // depth net that reads the far field short then does not pull the search deeper.
  bool absolute = true;
  double prior_margin = 0.005;  // the score a candidate turned 180 deg from the rotation prior must gain
  double position_margin = 0.005;  // the score a candidate 10 mm from the prior's position must gain
  // The first pose's roll (InitializeAtTrachea), which depth hardly sees in a round trachea:
  // "depth": as the search finds it; "bottom": a scope held as from the patient's head, the posterior
  // (membranous) wall at the bottom of the image (the camera's y axis, image down; the simulator's procedures
  // begin so), ranked by start_roll_margin; "rings": where the first frame shows the ringless back wall
  // (infer/posterior_wall.h): the search's candidates ranked by start_roll_margin about it, and the start turned
  // to it; a frame whose rings are not seen starts as "depth". An airway without a labelled left main bronchus
  // (PosteriorDirection) has no back to turn to: "depth". Selection starts (patient style, 15 mm below the entry):
  // roll 54 deg (median) from the depth, 5 deg from the rings (docs/tuning.md, "The automatic start").
  std::string start_roll = "rings";
  // The score a start turned 180 deg from the expected roll must gain, as prior_margin.
  double start_roll_margin = 0;
  void Check(const std::string& context = "centreline search") const;
};

// A stretch of one branch's axis, in mm from the branch's start.
struct AxisStretch {
  int branch = 0;
  double from_mm = 0, to_mm = 0;
};

// The trachea's axis from `first_mm` below its entry to `last_mm` (capped 5 mm short of the carina).
std::vector<AxisStretch> TracheaStretch(const AirwayTree& tree, double first_mm = 5, double last_mm = 1000);

// The parts of the branches' axes within `radius_mm` of `point_mm`: around a last good pose, the branch it was
// in and those that join it nearby (parent, children, siblings), where a lost scope can have gone.
std::vector<AxisStretch> StretchesNear(const AirwayTree& tree, const Eigen::Vector3d& point_mm, double radius_mm);

// `depth` and `camera` at the registration resolution (PrepareRegistrationDepth); `mask` optional, same size;
// `world_from_cam_prior` optional. Throws when the stretches hold no candidate.
RegistrationSummary SearchCentreline(const AirwayTree& tree, const std::vector<AxisStretch>& stretches,
                                     const cv::Mat1f& depth, const Camera& camera, const DepthRenderer& renderer,
                                     const RegistrationOptions& registration,
                                     const CentrelineSearchOptions& options = {}, const cv::Mat1b& mask = cv::Mat1b(),
                                     const std::optional<Eigen::Isometry3d>& world_from_cam_prior = std::nullopt);

// The first pose, from the trachea (where a scope starts). `back_in_image`: where the frame shows the posterior
// wall (FindPosteriorWall), for options.start_roll "rings". `start_depth_mm` (optional): how far below the trachea's
// entry the first frame is expected (a video that begins as the scope enters); candidates are then ranked down by
// kStartPositionMargin per 10 mm from that point of the axis. Without it the whole trachea is searched alike, and on
// the depth net's output the search lands 11-70 mm too deep: the net reads the far carina short, which looks like
// a scope nearer to it.
constexpr double kStartPositionMargin = 0.02;
RegistrationSummary InitializeAtTrachea(const AirwayTree& tree, const cv::Mat1f& depth, const Camera& camera,
                                        const DepthRenderer& renderer, const RegistrationOptions& registration,
                                        const CentrelineSearchOptions& options = {},
                                        const cv::Mat1b& mask = cv::Mat1b(),
                                        std::optional<double> start_depth_mm = std::nullopt,
                                        const std::optional<Eigen::Vector2d>& back_in_image = std::nullopt);

}  // namespace ddvnb
