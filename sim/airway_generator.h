#pragma once
// Procedural human-like airway trees: anatomical trachea, main and lobar bronchi (AIRWAY-FACTS.md), then
// dichotomous branching below the lobar level by Kitaoka's diameter and length rules. Space is not divided (no lung
// envelope): a branch that would come within min_wall_gap_mm of a non-adjacent one is tried again or cut, so
// lumens never cross. Each seed is a distinct patient.
#include <cstdint>
#include <string>

#include "sim/airway_tree.h"

namespace ddvnb {

class ConfigReader;

struct AirwayGeneratorOptions {
  double trachea_length_min_mm = 100, trachea_length_max_mm = 120;
  double trachea_diameter_min_mm = 15, trachea_diameter_max_mm = 20;
  double right_main_angle_min_deg = 20, right_main_angle_max_deg = 30;
  double left_main_angle_min_deg = 40, left_main_angle_max_deg = 50;
  int max_generation = 7;               // trachea = 0; at least 6
  double min_diameter_mm = 1.5;         // stop branching below this
  double kitaoka_exponent = 2.8;        // n in d1 = d0 r^(1/n)
  double flow_ratio_min = 0.3, flow_ratio_max = 0.5;  // r of the smaller daughter
  double length_to_diameter = 3.0;      // branch length ~ 3 x diameter
  double length_jitter = 0.25;          // relative, uniform +-
  double plane_rotation_jitter_deg = 20;  // around the 90 deg plane rotation
  double min_wall_gap_mm = 1.0;         // branches that would touch non-adjacent ones are tried again or cut
  // Real bronchi curve and taper. Each bronchus (the trachea stays straight) bows sideways by up to this fraction
  // of its length (a half sine wave; 0.08 turns its ends ~14 deg from its chord), and narrows from (1 + taper / 2)
  // to (1 - taper / 2) times its radius; either makes it a polyline in centerline.yaml. 0 and 0: straight tubes.
  double curvature = 0;
  double taper = 0;

  void Check(const std::string& context = "airway") const;
};

AirwayGeneratorOptions ReadAirwayGeneratorOptions(const ConfigReader& section);

// World frame: LPS-like, x to the patient's left, y posterior, z superior; the trachea's entry is at the
// origin and it runs down -z.
AirwayTree GenerateAirwayTree(const AirwayGeneratorOptions& options, uint64_t seed);

}  // namespace ddvnb
