#pragma once
// The scope's image area on simulated frames. A bronchoscope's video is round or octagonal (AIRWAY-FACTS.md), black
// beyond the rim; the rim is drawn about the principal point, where the lens's image circle is centred. The mask goes
// with the sequence (mask.png, named in its camera.yaml), as a user's own scope gives it (DESIGN.md).
#include <string>

#include <opencv2/core.hpp>

#include "core/camera.h"

namespace ddvnb {

class ConfigReader;

struct ScopeMaskOptions {
  // none (the whole frame), round, or octagon (a regular octagon: flats across, up and down and on the diagonals).
  std::string shape = "none";
  // The rim's distance from the principal point (the circle's radius, the octagon's flats), as a share of half the
  // frame's shorter side: 1 touches the frame's edges, less leaves black all round, more cuts the rim by the edges.
  double radius = 1.0;

  bool Active() const { return shape != "none"; }
  // InvalidOptions naming `context` and the field: an unknown shape, a radius not in (0, 2].
  void Check(const std::string& context) const;
};

// The `scope_mask:` section of a sim config (keys shape and radius, both optional; no section: none).
ScopeMaskOptions ReadScopeMaskOptions(const ConfigReader& config, const std::string& section);

// 255 inside the rim, 0 beyond, at the camera's size; a pixel is inside when its centre is. Empty when !Active().
cv::Mat1b DrawScopeMask(const Camera& camera, const ScopeMaskOptions& options);

}  // namespace ddvnb
