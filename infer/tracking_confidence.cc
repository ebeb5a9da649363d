#include "infer/tracking_confidence.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"
#include "core/error.h"

namespace ddvnb {

void ConfidenceOptions::Check(const std::string& context) const {
  CheckOption(std::isfinite(ncc_low) && ncc_low > -1 && ncc_low < 1, context, "ncc", "low must be in (-1, 1)", ncc_low);
  CheckOption(std::isfinite(ncc_high) && ncc_high > ncc_low && ncc_high < 1, context, "ncc",
              "high must be in (low, 1)", ncc_high);
  CheckOption(half_life_frames > 0, context, "half_life_frames", "must be > 0", half_life_frames);
  CheckOption(outside_frames >= 0, context, "outside_frames", "must be >= 0", outside_frames);
}

ConfidenceOptions ReadConfidenceOptions(const ConfigReader& section) {
  ConfidenceOptions o;
  section.GetRange("ncc", &o.ncc_low, &o.ncc_high);
  o.half_life_frames = section.Get<int>("half_life_frames", o.half_life_frames);
  o.outside_frames = section.Get<int>("outside_frames", o.outside_frames);
  o.Check(section.source());
  return o;
}

double TrackingConfidence(const ConfidenceEvidence& evidence, const ConfidenceOptions& options) {
  if (evidence.lost) return 0;
  const double match = (evidence.ncc + 0.5 * evidence.guess_ncc) / 1.5;
  const double miss = std::max(1 - match, 1e-9);
  double confidence = std::clamp(std::log(miss / (1 - options.ncc_low)) /
                                     std::log((1 - options.ncc_high) / (1 - options.ncc_low)),
                                 0.0, 1.0);
  confidence *= std::exp2(-double(evidence.frames_since_registration) / options.half_life_frames);
  if (evidence.frames_since_outside >= 0 && evidence.frames_since_outside < options.outside_frames) confidence *= 0.5;
  return confidence;
}

}  // namespace ddvnb
