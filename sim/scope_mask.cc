#include "sim/scope_mask.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"
#include "core/error.h"

namespace ddvnb {

void ScopeMaskOptions::Check(const std::string& context) const {
  CheckOption(shape == "none" || shape == "round" || shape == "octagon", context, "scope_mask.shape",
              "must be none, round or octagon", shape);
  CheckOption(std::isfinite(radius) && radius > 0 && radius <= 2, context, "scope_mask.radius", "must be in (0, 2]",
              radius);
}

ScopeMaskOptions ReadScopeMaskOptions(const ConfigReader& config, const std::string& section) {
  ScopeMaskOptions o;
  if (!config.Has(section)) return o;
  const ConfigReader s = config.Section(section);
  o.shape = s.Get<std::string>("shape", o.shape);
  o.radius = s.Get<double>("radius", o.radius);
  o.Check(config.source());
  return o;
}

cv::Mat1b DrawScopeMask(const Camera& camera, const ScopeMaskOptions& options) {
  if (!options.Active()) return cv::Mat1b();
  const double rim = options.radius * 0.5 * std::min(camera.width, camera.height);
  const bool round = options.shape == "round";
  cv::Mat1b mask(camera.height, camera.width);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const double x = std::abs(u - camera.cx), y = std::abs(v - camera.cy);
      // The octagon's diagonal flats lie at x + y = rim sqrt(2): the distance from the centre is the same.
      const bool inside = round ? x * x + y * y <= rim * rim : std::max(x, y) <= rim && x + y <= rim * std::sqrt(2.0);
      mask(v, u) = inside ? 255 : 0;
    }
  return mask;
}

}  // namespace ddvnb
