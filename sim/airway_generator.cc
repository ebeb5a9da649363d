#include "sim/airway_generator.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "core/config.h"
#include "core/error.h"

namespace ddvnb {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Closest distance between segments [p0, p1] and [q0, q1] (sampled on one, exact on the other: precise
// enough for a clearance test at the mesh's resolution).
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                       const Eigen::Vector3d& q1) {
  double best = std::numeric_limits<double>::infinity();
  constexpr int kSamples = 16;
  for (int i = 0; i <= kSamples; ++i) best = std::min(best, DistanceToSegment(p0 + (p1 - p0) * (double(i) / kSamples), q0, q1));
  return best;
}

Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& d) {
  const Eigen::Vector3d helper = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(helper).normalized();
}

class Grower {
 public:
  Grower(const AirwayGeneratorOptions& options, uint64_t seed) : options_(options), rng_(seed) {}

  AirwayTree Grow() {
    const double trachea_length = Uniform(options_.trachea_length_min_mm, options_.trachea_length_max_mm);
    const double trachea_radius = 0.5 * Uniform(options_.trachea_diameter_min_mm, options_.trachea_diameter_max_mm);
    // A slight anterior-posterior and lateral lean of the trachea.
    const Eigen::Vector3d trachea_dir =
        (Eigen::Vector3d(Uniform(-0.05, 0.05), Uniform(-0.08, 0.02), -1.0)).normalized();
    const int trachea = Add(-1, Eigen::Vector3d::Zero(), trachea_dir * trachea_length, trachea_radius, 0, "trachea");

    // Carina: the branching plane is roughly coronal (normal along y, posterior).
    const Eigen::Vector3d coronal_normal = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d lateral_left = trachea_dir.cross(coronal_normal).normalized();  // towards +x
    const double right_angle = Uniform(options_.right_main_angle_min_deg, options_.right_main_angle_max_deg) * kDeg;
    const double left_angle = Uniform(options_.left_main_angle_min_deg, options_.left_main_angle_max_deg) * kDeg;
    const Eigen::Vector3d right_dir = std::cos(right_angle) * trachea_dir - std::sin(right_angle) * lateral_left;
    const Eigen::Vector3d left_dir = std::cos(left_angle) * trachea_dir + std::sin(left_angle) * lateral_left;
    const Eigen::Vector3d carina = branches_[trachea].end_mm;
    const double right_main_radius = 0.5 * Uniform(13.5, 16.0) * trachea_radius / 8.5;
    const double left_main_radius = 0.5 * Uniform(11.0, 13.0) * trachea_radius / 8.5;
    const int right_main = Add(trachea, carina, carina + right_dir * Uniform(20, 25), right_main_radius, 1, "RMB");
    const int left_main = Add(trachea, carina, carina + left_dir * Uniform(45, 50), left_main_radius, 1, "LMB");

    // Right: upper lobe bronchus leaves laterally ~20 mm below the carina; the bronchus intermedius continues
    // and splits into middle (anterior) and lower lobe bronchi. Left: upper and lower lobe bronchi.
    const Eigen::Vector3d down = trachea_dir;
    const Eigen::Vector3d right = -lateral_left, left = lateral_left, anterior = -coronal_normal;
    Lobar(right_main, Mix(right, 0.9, Eigen::Vector3d::UnitZ(), 0.35), 0.62, 12.0, "RUL", coronal_normal);
    const int intermedius =
        Lobar(right_main, Mix(down, 1.0, right, 0.15), 0.82, Uniform(20, 28), "BI", right, /*split=*/false);
    Lobar(intermedius, Mix(anterior, 1.0, down, 0.6), 0.6, 10.0, "RML", right);
    Lobar(intermedius, Mix(down, 1.0, Mix(right, 0.2, -anterior, 0.2), 1.0), 0.8, 12.0, "RLL", anterior);
    Lobar(left_main, Mix(left, 0.6, Mix(Eigen::Vector3d::UnitZ(), 0.5, anterior, 0.3), 1.0), 0.75, 12.0, "LUL",
          coronal_normal);
    Lobar(left_main, Mix(down, 1.0, left, 0.3), 0.8, 14.0, "LLL", anterior);

    for (size_t i = 0; i < pending_.size(); ++i) Split(pending_[i]);
    AirwayTree tree;
    tree.branches = std::move(branches_);
    return tree;
  }

 private:
  struct Pending { int branch; Eigen::Vector3d plane_normal; };

  double Uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  static Eigen::Vector3d Mix(const Eigen::Vector3d& a, double wa, const Eigen::Vector3d& b, double wb) {
    return (wa * a + wb * b).normalized();
  }

  int Add(int parent, const Eigen::Vector3d& start, const Eigen::Vector3d& end, double radius, int generation,
          const std::string& lobe) {
    Branch b;
    b.id = static_cast<int>(branches_.size());
    b.parent = parent;
    b.start_mm = start;
    b.end_mm = end;
    b.radius_mm = radius;
    b.generation = generation;
    b.lobe = lobe;
    branches_.push_back(b);
    if (parent >= 0) branches_[parent].children.push_back(b.id);
    return b.id;
  }

  // A lobar bronchus off `parent`'s end, with jittered direction; queued for Kitaoka splitting unless its
  // children are anatomical too (the bronchus intermedius).
  int Lobar(int parent, const Eigen::Vector3d& direction, double radius_ratio, double length, const std::string& lobe,
            const Eigen::Vector3d& plane_normal, bool split = true) {
    const Branch& p = branches_[parent];
    const Eigen::Vector3d jittered =
        (direction + Eigen::Vector3d(Uniform(-0.1, 0.1), Uniform(-0.1, 0.1), Uniform(-0.1, 0.1))).normalized();
    const int id = Add(parent, p.end_mm, p.end_mm + jittered * length * Uniform(0.85, 1.15),
                       p.radius_mm * radius_ratio, p.generation + 1, lobe);
    if (split) pending_.push_back({id, plane_normal});
    return id;
  }

  bool Clear(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double radius, int parent) const {
    // Above the carina's level (minus a margin) there is no lung tissue to supply.
    if (end.z() > branches_[1].start_mm.z() + 25.0) return false;
    for (const Branch& b : branches_) {
      if (b.id == parent || b.parent == parent) continue;  // they meet this branch at its start by design
      if (SegmentDistance(start, end, b.start_mm, b.end_mm) < radius + b.radius_mm + options_.min_wall_gap_mm)
        return false;
    }
    return true;
  }

  void Split(const Pending& pending) {
    const Branch parent = branches_[pending.branch];
    const double d0 = 2 * parent.radius_mm;
    if (parent.generation >= options_.max_generation) return;
    const double n = options_.kitaoka_exponent;
    const double r = Uniform(options_.flow_ratio_min, options_.flow_ratio_max);
    const double d1 = d0 * std::pow(r, 1 / n), d2 = d0 * std::pow(1 - r, 1 / n);
    const double cos1 = (1 + std::pow(r, 4 / n) - std::pow(1 - r, 4 / n)) / (2 * std::pow(r, 2 / n));
    const double cos2 = (1 + std::pow(1 - r, 4 / n) - std::pow(r, 4 / n)) / (2 * std::pow(1 - r, 2 / n));
    const double theta1 = std::acos(std::clamp(cos1, -1.0, 1.0)), theta2 = std::acos(std::clamp(cos2, -1.0, 1.0));
    const Eigen::Vector3d d = parent.Direction();
    // The branching plane contains d; it is turned ~90 deg from the parent's, tried at a few angles until
    // both daughters clear the rest of the tree.
    Eigen::Vector3d normal = pending.plane_normal - pending.plane_normal.dot(d) * d;
    normal = normal.norm() > 1e-6 ? normal.normalized() : AnyPerpendicular(d);
    const double base = (90 + Uniform(-1, 1) * options_.plane_rotation_jitter_deg) * kDeg;
    for (double attempt : {0.0, 1.0, -1.0, 2.0, -2.0, 3.0}) {
      const Eigen::Vector3d plane_normal = Eigen::AngleAxisd(base + attempt * 30 * kDeg, d) * normal;
      const Eigen::Vector3d u = plane_normal.cross(d).normalized();
      bool placed = false;
      for (int side : {1, -1}) {  // which side the smaller daughter takes
        const Eigen::Vector3d dir1 = std::cos(theta1) * d + side * std::sin(theta1) * u;
        const Eigen::Vector3d dir2 = std::cos(theta2) * d - side * std::sin(theta2) * u;
        const double length1 = options_.length_to_diameter * d1 * Uniform(1 - options_.length_jitter, 1 + options_.length_jitter);
        const double length2 = options_.length_to_diameter * d2 * Uniform(1 - options_.length_jitter, 1 + options_.length_jitter);
        const Eigen::Vector3d end1 = parent.end_mm + dir1 * length1, end2 = parent.end_mm + dir2 * length2;
        const bool ok1 = d1 >= options_.min_diameter_mm && Clear(parent.end_mm, end1, d1 / 2, parent.id);
        const bool ok2 = d2 >= options_.min_diameter_mm && Clear(parent.end_mm, end2, d2 / 2, parent.id);
        if (!(ok1 && ok2) && attempt != 3.0) continue;  // last attempt: keep whichever daughter fits
        const Eigen::Vector3d next_normal = plane_normal;
        if (ok2) pending_.push_back({Add(parent.id, parent.end_mm, end2, d2 / 2, parent.generation + 1, parent.lobe), next_normal});
        if (ok1) pending_.push_back({Add(parent.id, parent.end_mm, end1, d1 / 2, parent.generation + 1, parent.lobe), next_normal});
        placed = true;
        break;
      }
      if (placed) return;
    }
  }

  const AirwayGeneratorOptions& options_;
  std::mt19937_64 rng_;
  std::vector<Branch> branches_;
  std::vector<Pending> pending_;
};

}  // namespace

void AirwayGeneratorOptions::Check(const std::string& context) const {
  CheckOption(trachea_length_min_mm > 0 && trachea_length_min_mm <= trachea_length_max_mm, context,
              "trachea_length_mm", "must be a positive [min, max] range", trachea_length_min_mm);
  CheckOption(trachea_diameter_min_mm > 0 && trachea_diameter_min_mm <= trachea_diameter_max_mm, context,
              "trachea_diameter_mm", "must be a positive [min, max] range", trachea_diameter_min_mm);
  CheckOption(max_generation >= 1 && max_generation <= 12, context, "max_generation", "must be in [1, 12]",
              max_generation);
  CheckOption(min_diameter_mm > 0, context, "min_diameter_mm", "must be > 0", min_diameter_mm);
  CheckOption(kitaoka_exponent > 1, context, "kitaoka_exponent", "must be > 1", kitaoka_exponent);
  CheckOption(flow_ratio_min > 0 && flow_ratio_min <= flow_ratio_max && flow_ratio_max <= 0.5, context, "flow_ratio",
              "must satisfy 0 < min <= max <= 0.5", flow_ratio_min);
  CheckOption(length_to_diameter > 0, context, "length_to_diameter", "must be > 0", length_to_diameter);
  CheckOption(length_jitter >= 0 && length_jitter < 1, context, "length_jitter", "must be in [0, 1)", length_jitter);
  CheckOption(min_wall_gap_mm >= 0, context, "min_wall_gap_mm", "must be >= 0", min_wall_gap_mm);
  CheckOption(curvature >= 0 && curvature <= 0.2, context, "curvature", "must be in [0, 0.2]", curvature);
  CheckOption(taper >= 0 && taper <= 0.6, context, "taper", "must be in [0, 0.6]", taper);
}

AirwayGeneratorOptions ReadAirwayGeneratorOptions(const ConfigReader& section) {
  AirwayGeneratorOptions o;
  section.GetRange("trachea_length_mm", &o.trachea_length_min_mm, &o.trachea_length_max_mm);
  section.GetRange("trachea_diameter_mm", &o.trachea_diameter_min_mm, &o.trachea_diameter_max_mm);
  section.GetRange("right_main_angle_deg", &o.right_main_angle_min_deg, &o.right_main_angle_max_deg);
  section.GetRange("left_main_angle_deg", &o.left_main_angle_min_deg, &o.left_main_angle_max_deg);
  section.GetRange("flow_ratio", &o.flow_ratio_min, &o.flow_ratio_max);
  o.max_generation = section.Get<int>("max_generation", o.max_generation);
  o.min_diameter_mm = section.Get<double>("min_diameter_mm", o.min_diameter_mm);
  o.kitaoka_exponent = section.Get<double>("kitaoka_exponent", o.kitaoka_exponent);
  o.length_to_diameter = section.Get<double>("length_to_diameter", o.length_to_diameter);
  o.length_jitter = section.Get<double>("length_jitter", o.length_jitter);
  o.plane_rotation_jitter_deg = section.Get<double>("plane_rotation_jitter_deg", o.plane_rotation_jitter_deg);
  o.min_wall_gap_mm = section.Get<double>("min_wall_gap_mm", o.min_wall_gap_mm);
  o.curvature = section.Get<double>("curvature", o.curvature);
  o.taper = section.Get<double>("taper", o.taper);
  o.Check(section.source());
  return o;
}

namespace {

// Bows and tapers every bronchus along a polyline with a point every <= 1 mm, its ends where they were. Its own
// random stream: a tree without curvature or taper is the one the seed always gave.
void CurveAndTaper(const AirwayGeneratorOptions& options, uint64_t seed, AirwayTree* tree) {
  if (options.curvature <= 0 && options.taper <= 0) return;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ull);
  std::uniform_real_distribution<double> unit(0, 1);
  for (Branch& b : tree->branches) {
    if (b.parent < 0) continue;
    const Eigen::Vector3d chord = b.end_mm - b.start_mm;
    const Eigen::Vector3d side = Eigen::AngleAxisd(2 * M_PI * unit(rng), b.Direction()) * AnyPerpendicular(b.Direction());
    const double bow = options.curvature * b.Length() * (0.3 + 0.7 * unit(rng));
    // The bow's arc is at most ~10 % longer than its chord (0.2 of the length, the most curvature allows).
    const int segments = std::max(2, int(std::ceil(1.15 * b.Length())));
    for (int k = 0; k <= segments; ++k) {
      const double t = double(k) / segments;
      b.polyline.push_back({b.start_mm + t * chord + bow * std::sin(M_PI * t) * side,
                            b.radius_mm * (1 + options.taper * (0.5 - t))});
    }
  }
}

}  // namespace

AirwayTree GenerateAirwayTree(const AirwayGeneratorOptions& options, uint64_t seed) {
  options.Check();
  AirwayTree tree = Grower(options, seed).Grow();
  CurveAndTaper(options, seed, &tree);
  tree.Check("generated airway");
  return tree;
}

}  // namespace ddvnb
