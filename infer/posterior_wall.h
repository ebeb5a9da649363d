#pragma once
// Where a frame shows the back of the trachea. Depth does not see a round trachea's roll, but a bronchoscopist
// does: the cartilage rings run round the front and sides and stop at the flat membranous posterior wall
// (AIRWAY-FACTS), an arc of about a third of the circumference without them. Seen down the airway, a ring's edges
// are closed curves about the lumen (the frame's darkest part, lit from the scope), so their gradients point along
// the radius from it, where a vessel's or the mottling's point every way. The share of the radial part in the
// gradient energy, in sectors of image angle about the lumen, dips over the ringless arc; the arc of the deepest
// dip is the back.
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace ddvnb {

struct PosteriorWallOptions {
  // The ringless arc's width in image angle. The simulator's shader drops the rings where the wall faces within
  // 53-66 deg of the back; 126 deg gave the best directions on the selection starts (108 and 137: worse).
  double arc_deg = 126;
  // Whether the frame shows concentric edges at all: the radial share of the lit wall's gradient energy about the
  // lumen, 1 for concentric edges only, 0 for edges every way, < 0 where a fast scope's blur smears the frame
  // along the radius (and the arc found is no guide: the mismatch test's first frames, -0.23 and -0.06, the second
  // 71 deg off). Rings give 0.04-0.68 on the first frames of 10 selection procedures (prepared as the tracker
  // prepares them; the back within 1-6 deg) and 0.45 or more on 95 % of the selection starts; a trachea without
  // rings 0.04, as one faint first frame. Past the trachea, where there are none, branch openings give 0.32
  // (median): the cue is for the trachea, where a start is.
  double min_ring_share = 0.1;
  // The least contrast of the arc (the radial share beside it minus within it) at which its direction is trusted.
  // Selection starts and first frames (patient and phantom styles, 128 px; a 2-5 px band on unprepared frames, as
  // first measured): below 0.15 the direction is off by 25 deg (median), 0.15-0.2 by 13, above 0.2 by 4-7 deg.
  double min_contrast = 0.2;
  void Check(const std::string& context = "posterior wall") const;
};

struct PosteriorWall {
  bool found = false;  // ring_share >= min_ring_share and contrast >= min_contrast
  Eigen::Vector2d back_in_image{0, 1};  // unit, image axes (x right, y down): from the lumen towards the back
  Eigen::Vector2d lumen_px{0, 0};  // the darkest point, where the arc's angles are measured from
  double ring_share = 0;  // of the whole lit wall
  double contrast = 0;    // of the best arc
  std::string BriefReport() const;
};

// `frame`: a prepared frame (BGR; any size, the scales follow its width); `mask`: the scope mask at its size
// (optional; without one the frame's black corners are left out).
PosteriorWall FindPosteriorWall(const cv::Mat3b& frame, const cv::Mat1b& mask = cv::Mat1b(),
                                const PosteriorWallOptions& options = {});

// `world_from_cam` turned about its optical axis until `posterior` (a world direction, the patient's back) appears
// along `back_in_image` from the image's centre; unchanged where the back lies along the optical axis.
Eigen::Isometry3d TurnedToBack(const Eigen::Isometry3d& world_from_cam, const Eigen::Vector3d& posterior,
                               const Eigen::Vector2d& back_in_image);

}  // namespace ddvnb
