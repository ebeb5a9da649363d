#pragma once
// How much a tracked pose can be trusted, per frame (OUT_frames.csv's `confidence`, 0-1): from the evidence the
// tracker has, never the truth. On whole procedures under CT-to-body mismatch the error grows as it falls (the
// table in the README's "The world is not the model"); it is a ranking, not a probability.
#include <string>

namespace ddvnb {

class ConfigReader;

struct ConfidenceOptions {
  // The last registration's match q = (NCC + NCC at its guess / 2) / 1.5 (the guess's: how far the ego-motion had
  // gone from what the model shows) gives 0 at ncc_low and 1 at ncc_high, on the log of 1 - q (NCC saturates
  // near 1: 0.99 and 0.999 are far apart).
  double ncc_low = 0.9, ncc_high = 0.995;
  int half_life_frames = 150;  // without a registration, the confidence halves every this many frames
  int outside_frames = 10;     // halved for this many frames after a pose was moved back inside the lumen
  void Check(const std::string& context = "confidence") const;
};

// A `confidence:` section: ncc: [low, high], half_life_frames, outside_frames.
ConfidenceOptions ReadConfidenceOptions(const ConfigReader& section);

struct ConfidenceEvidence {
  double ncc = 1, guess_ncc = 1;     // the last registration's (none yet: the start, trusted as given)
  int frames_since_registration = 0;  // (or since the start)
  int frames_since_outside = -1;      // since a pose was last moved back inside the lumen; -1: never
  bool lost = false;                  // the tracker believes it has lost the scope: 0
};

double TrackingConfidence(const ConfidenceEvidence& evidence, const ConfidenceOptions& options);

}  // namespace ddvnb
