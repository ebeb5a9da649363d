#pragma once
// What real bronchoscope frames have and shaded ones do not: motion blur from the camera's velocity, saturated
// specular highlights, bubbles and mucus over part of the view for a few frames, exposure jumps of the auto-gain,
// and a frame or two of near-black (the scope against the wall). Applied to a shaded frame; the depth and the
// poses stay the truth. Events are planned for the whole sequence from its seed, so frames can be made in any order.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/config.h"

namespace ddvnb {

struct ArtefactOptions {
  // The shutter's open fraction of the frame interval: each pixel integrates the scene over that much of the
  // camera's motion from the frame before (0: no motion blur).
  double motion_blur_exposure = 0;
  double specular_saturation = 0;  // the fraction of a frame's pixels, its brightest, blown out to white
  double occlusion_rate = 0;       // the fraction of frames with bubbles or mucus over part of the view
  double exposure_jump_rate = 0;   // ... whose auto-gain jumps (x1.25 to x1.8 or its inverse, a few frames)
  double dark_frame_rate = 0;      // ... near-black (one or two frames at a time)

  // The fields as the `artefacts:` section names them (render's flags: the same, with dashes).
  static const ConfigFields<ArtefactOptions>& Fields();
  // The rates of the "artefacts on" protocol (render --artefacts).
  static ArtefactOptions Typical();
  bool Active() const;
  // Error("<context>: <field> ...") for a value out of [0, 1] or not finite.
  void Check(const std::string& context) const;
};

// The `artefacts:` section of a sim config (every key optional; none: no artefacts).
ArtefactOptions ReadArtefactOptions(const ConfigReader& config, const std::string& section);

// A bubble (a thin bright ring with a highlight) or a mucus smear (a pale translucent blob), in the image's
// normalised coordinates (x, y in [0, 1]) and a radius as a fraction of the image's width.
struct Occluder {
  bool bubble = true;
  double x = 0.5, y = 0.5, radius = 0.1, opacity = 0.5;
};

// What happens to one frame.
struct FrameArtefacts {
  std::vector<Occluder> occluders;
  double gain = 1;   // an exposure jump's factor
  bool dark = false; // near-black
};

// Per frame of a sequence of `frames`, deterministic in the seed. Events start at random frames and last a few;
// their frames make up about each rate's fraction of the sequence.
std::vector<FrameArtefacts> PlanArtefacts(const ArtefactOptions& options, int frames, uint64_t seed);

// The frame with its artefacts. `depth_mm` and `cam_from_previous` (the camera's motion since the frame before;
// identity for the first) give the motion blur; `noise_seed` the dark frame's noise.
cv::Mat3b ApplyArtefacts(const cv::Mat3b& frame, const cv::Mat1f& depth_mm, const Camera& camera,
                         const Eigen::Isometry3d& cam_from_previous, const ArtefactOptions& options,
                         const FrameArtefacts& events, uint64_t noise_seed);

// The image motion (pixels, this frame minus the frame before) of each pixel's surface point under
// `cam_from_previous`; a pixel without depth moves as a point at infinity would.
cv::Mat2f ImageMotion(const cv::Mat1f& depth_mm, const Camera& camera, const Eigen::Isometry3d& cam_from_previous);

}  // namespace ddvnb
