#pragma once
// Finding the first pose without --init-pose: the scope starts in the trachea, so candidates along the trachea's
// centreline (every 5 mm, looking down it, 12 rolls) are scored by NCC minus the mean absolute depth difference
// (NCC alone cannot tell positions along a straight tube apart); the best few are registered with a wide search
// box and the same absolute term, and the best registration wins.
#include "infer/registration.h"
#include "sim/airway_tree.h"

namespace ddvnb {

struct InitialisationOptions {
  double first_mm = 5, last_mm = 1000, step_mm = 5;  // along the trachea from its entry (capped at its end)
  int rolls = 12;
  int refine = 3;                                   // candidates that get a full registration
  void Check(const std::string& context = "initialisation") const;
};

// `depth` and `camera` at the registration resolution (PrepareRegistrationDepth).
RegistrationSummary InitializeAtTrachea(const AirwayTree& tree, const cv::Mat1f& depth, const Camera& camera,
                                        const DepthRenderer& renderer, const RegistrationOptions& registration,
                                        const InitialisationOptions& options = {});

}  // namespace ddvnb
