#include "sim/camera_path.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "core/config.h"
#include "core/error.h"
#include "core/se3.h"

namespace ddvnb {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Smooth 1-D noise in [-1, 1] with unit feature length, from a seeded lattice.
class Noise1d {
 public:
  Noise1d(std::mt19937_64& rng, int size = 4096) : values_(size) {
    std::uniform_real_distribution<double> uniform(-1, 1);
    for (double& v : values_) v = uniform(rng);
  }
  double operator()(double x) const {
    const double f = std::floor(x);
    const double t = x - f;
    const double w = t * t * (3 - 2 * t);
    const size_t n = values_.size();
    const size_t i = size_t(int64_t(f) % int64_t(n) + int64_t(n)) % n;
    return values_[i] * (1 - w) + values_[(i + 1) % n] * w;
  }

 private:
  std::vector<double> values_;
};

// The route's centreline: a Catmull-Rom spline through the branch junctions, sampled by arc length.
class Centerline {
 public:
  Centerline(const AirwayTree& tree, const std::vector<int>& route, double start_depth_mm) {
    const Branch& trachea = tree.branches[route.front()];
    std::vector<Eigen::Vector3d> knots{trachea.start_mm + trachea.Direction() * start_depth_mm};
    std::vector<double> knot_radius{trachea.radius_mm};
    for (size_t i = 0; i < route.size(); ++i) {
      const Branch& b = tree.branches[route[i]];
      // The last branch ends one radius short of its closed tip.
      const Eigen::Vector3d end = i + 1 == route.size() ? b.end_mm - b.Direction() * std::min(b.radius_mm, 0.4 * b.Length()) : b.end_mm;
      const Eigen::Vector3d from = knots.back();
      // Thirds keep the spline straight along branches and bend it only near junctions.
      for (double f : {1.0 / 3, 2.0 / 3, 1.0}) {
        knots.push_back(from + f * (end - from));
        knot_radius.push_back(b.radius_mm);
      }
      if (i + 1 < route.size()) junction_knots_.push_back(knots.size() - 1);
    }
    constexpr int kSamplesPerSpan = 24;
    for (size_t k = 0; k + 1 < knots.size(); ++k) {
      const Eigen::Vector3d& p0 = knots[k == 0 ? 0 : k - 1];
      const Eigen::Vector3d& p1 = knots[k];
      const Eigen::Vector3d& p2 = knots[k + 1];
      const Eigen::Vector3d& p3 = knots[std::min(k + 2, knots.size() - 1)];
      for (int j = 0; j < kSamplesPerSpan; ++j) {
        const double t = double(j) / kSamplesPerSpan;
        const Eigen::Vector3d p = 0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t * t +
                                         (-p0 + 3 * p1 - 3 * p2 + p3) * t * t * t);
        Add(p, std::min(knot_radius[k], knot_radius[k + 1]));
      }
      if (std::find(junction_knots_.begin(), junction_knots_.end(), k + 1) != junction_knots_.end())
        junction_s_.push_back(arc_.back() + (points_.back() - p2).norm());
    }
    Add(knots.back(), knot_radius.back());
  }

  double Length() const { return arc_.back(); }
  const std::vector<double>& JunctionArcs() const { return junction_s_; }

  Eigen::Vector3d Point(double s) const { return Interpolate(points_, s); }
  double Radius(double s) const {
    const size_t i = Locate(s);
    return std::min(radius_[i], radius_[std::min(i + 1, radius_.size() - 1)]);
  }
  Eigen::Vector3d Tangent(double s) const {
    const double h = 0.5;
    return (Point(std::min(s + h, Length())) - Point(std::max(s - h, 0.0))).normalized();
  }

 private:
  void Add(const Eigen::Vector3d& p, double radius) {
    arc_.push_back(points_.empty() ? 0.0 : arc_.back() + (p - points_.back()).norm());
    points_.push_back(p);
    radius_.push_back(radius);
  }
  size_t Locate(double s) const {
    const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
    return it == arc_.begin() ? 0 : std::min(size_t(it - arc_.begin()) - 1, arc_.size() - 2);
  }
  Eigen::Vector3d Interpolate(const std::vector<Eigen::Vector3d>& values, double s) const {
    s = std::clamp(s, 0.0, Length());
    const size_t i = Locate(s);
    const double span = arc_[i + 1] - arc_[i];
    const double t = span > 0 ? (s - arc_[i]) / span : 0.0;
    return values[i] + t * (values[i + 1] - values[i]);
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<double> arc_, radius_, junction_s_;
  std::vector<size_t> junction_knots_;
};

// Lobe names of the generator: right lung RMB, RUL, BI, RML, RLL; left lung LMB, LUL, LLL.
bool OnSide(const Branch& branch, const std::string& side) {
  if (side == "any") return true;
  return !branch.lobe.empty() && branch.lobe != "trachea" &&
         (side == "right" ? (branch.lobe[0] == 'R' || branch.lobe == "BI") : branch.lobe[0] == 'L');
}

int PickTarget(const AirwayTree& tree, const std::string& side, std::mt19937_64& rng) {
  std::vector<int> candidates, shallow;
  for (int leaf : tree.Leaves()) {
    if (!OnSide(tree.branches[leaf], side)) continue;
    (tree.branches[leaf].generation >= 3 ? candidates : shallow).push_back(leaf);
  }
  if (candidates.empty()) candidates = shallow;
  if (candidates.empty()) throw Error(Cat("path: the airway has no leaf branch in the ", side, " lung (lobes unknown?)"));
  return candidates[std::uniform_int_distribution<size_t>(0, candidates.size() - 1)(rng)];
}

}  // namespace

void PathOptions::Check(const std::string& context) const {
  CheckOption(frames >= 1 && frames <= kMaxPathFrames, context, "frames",
              Cat("must be in [1, ", kMaxPathFrames, "] (", kMaxPathFrames, " frames are over 9 hours at 30 fps)"),
              frames);
  CheckOption(target_branch >= -1, context, "target_branch", "must be a branch id, or -1 for a random one",
              target_branch);
  CheckOption(side == "any" || side == "right" || side == "left", context, "side", "must be any, right or left", side);
  CheckOption(std::isfinite(fps) && fps > 0, context, "fps", "must be > 0", fps);
  CheckOption(speed_min_mm_s >= 0 && speed_min_mm_s <= speed_max_mm_s, context, "speed_mm_s",
              "must be a range 0 <= min <= max", speed_min_mm_s);
  CheckOption(start_depth_mm >= 0, context, "start_depth_mm", "must be >= 0", start_depth_mm);
  CheckOption(wall_margin_mm >= 0, context, "wall_margin_mm", "must be >= 0", wall_margin_mm);
  CheckOption(scope_clearance_mm >= 0, context, "scope_clearance_mm", "must be >= 0", scope_clearance_mm);
  CheckOption(lateral_wander >= 0 && lateral_wander <= 1, context, "lateral_wander", "must be in [0, 1]",
              lateral_wander);
  CheckOption(look_ahead_mm > 0, context, "look_ahead_mm", "must be > 0", look_ahead_mm);
  CheckOption(pause_probability >= 0 && pause_probability <= 1, context, "pause_probability", "must be in [0, 1]",
              pause_probability);
  CheckOption(backup_probability >= 0 && backup_probability <= 1, context, "backup_probability",
              "must be in [0, 1]", backup_probability);
}

PathOptions ReadPathOptions(const ConfigReader& s) {
  PathOptions o;
  o.frames = s.Get<int>("frames", o.frames);
  o.fps = s.Get<double>("fps", o.fps);
  o.target_branch = s.Get<int>("target_branch", o.target_branch);
  o.side = s.Get<std::string>("side", o.side);
  s.GetRange("speed_mm_s", &o.speed_min_mm_s, &o.speed_max_mm_s);
  o.start_depth_mm = s.Get<double>("start_depth_mm", o.start_depth_mm);
  o.wall_margin_mm = s.Get<double>("wall_margin_mm", o.wall_margin_mm);
  o.scope_clearance_mm = s.Get<double>("scope_clearance_mm", o.scope_clearance_mm);
  o.lateral_wander = s.Get<double>("lateral_wander", o.lateral_wander);
  o.look_ahead_mm = s.Get<double>("look_ahead_mm", o.look_ahead_mm);
  o.jitter_deg = s.Get<double>("jitter_deg", o.jitter_deg);
  o.roll_deg = s.Get<double>("roll_deg", o.roll_deg);
  o.pause_probability = s.Get<double>("pause_probability", o.pause_probability);
  o.pause_s = s.Get<double>("pause_s", o.pause_s);
  o.backup_probability = s.Get<double>("backup_probability", o.backup_probability);
  o.backup_mm = s.Get<double>("backup_mm", o.backup_mm);
  o.Check(s.source());
  return o;
}

std::string PathSummary::BriefReport() const {
  return Cat("path: ", route.size(), " branches to ", route.empty() ? -1 : route.back(),
             requested_target >= 0 && !route.empty() && route.back() != requested_target
                 ? Cat(" (target ", requested_target, " is too narrow for the scope)")
                 : std::string(),
             ", travelled ", travelled_mm,
             " mm, min wall clearance ", min_wall_clearance_mm, " mm, ", pauses, " pauses, ", backups, " back-ups",
             reached_target ? ", target reached" : "");
}

Trajectory PlanPath(const AirwayTree& tree, const PathOptions& options, uint64_t seed, PathSummary* summary) {
  options.Check();
  tree.Check("airway");
  std::mt19937_64 rng(seed);
  const int target = options.target_branch >= 0 ? options.target_branch : PickTarget(tree, options.side, rng);
  std::vector<int> route = tree.RouteTo(target);
  // The scope cannot enter branches narrower than its margin: the route ends before the first one.
  for (size_t i = 1; i < route.size(); ++i)
    if (tree.branches[route[i]].radius_mm < options.wall_margin_mm + options.scope_clearance_mm) {
      route.resize(i);
      break;
    }
  const Centerline line(tree, route, options.start_depth_mm);
  const Noise1d speed_noise(rng), wander_x(rng), wander_y(rng), yaw_noise(rng), pitch_noise(rng), roll_noise(rng);
  std::uniform_real_distribution<double> unit(0, 1);
  const double dt = 1 / options.fps;

  // Arc-length position per frame, from a speed that wanders smoothly, with events at carinas.
  std::vector<double> arc(options.frames);
  double s = 0, velocity = 0, pause_left = 0, backup_left = 0;
  int direction = 1, pauses = 0, backups = 0;
  size_t next_junction = 0;
  const auto& junctions = line.JunctionArcs();
  for (int i = 0; i < options.frames; ++i) {
    arc[i] = s;
    const double t = i * dt;
    double target_speed = options.speed_min_mm_s + (options.speed_max_mm_s - options.speed_min_mm_s) *
                                                       (0.5 + 0.5 * speed_noise(t / 2.0));
    if (pause_left > 0) {
      pause_left -= dt;
      target_speed = 0;
    } else if (backup_left > 0) {
      target_speed = -0.5 * target_speed;
    }
    velocity += (direction * target_speed - velocity) * std::min(1.0, dt / 0.25);  // the hand's inertia
    s += velocity * dt;
    if (backup_left > 0 && velocity < 0) backup_left = std::max(0.0, backup_left + velocity * dt);
    if (direction > 0 && next_junction < junctions.size() && s >= junctions[next_junction] - 2.0) {
      ++next_junction;
      if (unit(rng) < options.pause_probability) {
        pause_left = options.pause_s * (0.5 + unit(rng));
        ++pauses;
        if (unit(rng) < options.backup_probability) {
          backup_left = options.backup_mm * (0.5 + unit(rng));
          ++backups;
        }
      }
    }
    if (s >= line.Length()) {  // reached the target: withdraw
      s = line.Length();
      direction = -1;
      velocity = 0;
    }
    if (s <= 0) {
      s = 0;
      direction = 1;
      velocity = 0;
    }
  }

  // Positions: centreline plus a smooth off-axis wander in a frame transported along the centreline, scaled down
  // where it would break the wall margin. The scale is a moving average of a running minimum, so it never
  // exceeds the safe one at any point and changes smoothly.
  constexpr double kStep = 0.5;  // mm
  const int samples = int(line.Length() / kStep) + 2;
  std::vector<Eigen::Vector3d> wander(samples);
  std::vector<double> safe_scale(samples);
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitY();
  for (int k = 0; k < samples; ++k) {
    const double sk = std::min(k * kStep, line.Length());
    const Eigen::Vector3d tangent = line.Tangent(sk);
    e1 = (e1 - e1.dot(tangent) * tangent).normalized();
    const Eigen::Vector3d e2 = tangent.cross(e1);
    const double free_radius = std::max(0.0, line.Radius(sk) - options.wall_margin_mm);
    wander[k] = options.lateral_wander * free_radius * (wander_x(sk / 15.0) * e1 + wander_y(sk / 15.0 + 100) * e2) /
                std::sqrt(2.0);
    safe_scale[k] = 0;
    for (double scale : {1.0, 0.5, 0.25, 0.125})
      if (tree.SignedDistance(line.Point(sk) + scale * wander[k]) <= -options.wall_margin_mm) {
        safe_scale[k] = scale;
        break;
      }
  }
  const auto filter = [&](const std::vector<double>& in, int radius, bool minimum) {
    std::vector<double> out(in.size());
    for (int k = 0; k < samples; ++k) {
      double acc = minimum ? 1.0 : 0.0;
      int count = 0;
      for (int q = std::max(0, k - radius); q <= std::min(samples - 1, k + radius); ++q, ++count)
        acc = minimum ? std::min(acc, in[q]) : acc + in[q];
      out[k] = minimum ? acc : acc / count;
    }
    return out;
  };
  safe_scale = filter(filter(safe_scale, int(10 / kStep), true), int(5 / kStep), false);
  const auto offset_at = [&](double sk) {
    const double x = std::clamp(sk / kStep, 0.0, double(samples - 1));
    const int k = std::min(int(x), samples - 2);
    const double t = x - k;
    return Eigen::Vector3d((1 - t) * safe_scale[k] * wander[k] + t * safe_scale[k + 1] * wander[k + 1]);
  };

  Trajectory trajectory(options.frames);
  Eigen::Vector3d up_reference = Eigen::Vector3d::UnitY();  // posterior; parallel-transported over the frames
  double min_clearance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < options.frames; ++i) {
    const double si = arc[i];
    const Eigen::Vector3d tangent = line.Tangent(si);
    const Eigen::Vector3d offset = offset_at(si);
    const Eigen::Vector3d position = line.Point(si) + offset;
    min_clearance = std::min(min_clearance, -tree.SignedDistance(position));

    // Orientation: look ahead along the path, with tremor and roll.
    // Near the route's end the look-ahead point continues straight along the last tangent.
    const double ahead_s = si + options.look_ahead_mm;
    const Eigen::Vector3d ahead = line.Point(std::min(ahead_s, line.Length())) +
                                  std::max(0.0, ahead_s - line.Length()) * line.Tangent(line.Length()) +
                                  offset * 0.5;
    Eigen::Vector3d z_axis = (ahead - position).norm() > 1e-3 ? (ahead - position).normalized() : tangent;
    const double time = i * dt;
    const Eigen::Vector3d y_axis0 = (up_reference - up_reference.dot(z_axis) * z_axis).normalized();
    const Eigen::Vector3d x_axis0 = y_axis0.cross(z_axis);
    z_axis = (Eigen::AngleAxisd(options.jitter_deg * kDeg * yaw_noise(time * 1.5), y_axis0) *
              Eigen::AngleAxisd(options.jitter_deg * kDeg * pitch_noise(time * 1.5), x_axis0) * z_axis)
                 .normalized();
    Eigen::Vector3d y_axis = (up_reference - up_reference.dot(z_axis) * z_axis).normalized();
    up_reference = y_axis;  // parallel transport: no flips, whatever the path does
    y_axis = Eigen::AngleAxisd(options.roll_deg * kDeg * roll_noise(time / 3.0), z_axis) * y_axis;
    Eigen::Matrix3d rotation;
    rotation.col(0) = y_axis.cross(z_axis);
    rotation.col(1) = y_axis;
    rotation.col(2) = z_axis;
    trajectory[i].timestamp_s = time;
    trajectory[i].world_from_cam.linear() = rotation;
    trajectory[i].world_from_cam.translation() = position;
  }
  if (summary) {
    summary->route = route;
    summary->requested_target = target;
    summary->travelled_mm = 0;
    for (int i = 1; i < options.frames; ++i)
      summary->travelled_mm += (trajectory[i].world_from_cam.translation() - trajectory[i - 1].world_from_cam.translation()).norm();
    summary->min_wall_clearance_mm = min_clearance;
    summary->pauses = pauses;
    summary->backups = backups;
    summary->reached_target = *std::max_element(arc.begin(), arc.end()) >= line.Length() - 1e-6;
  }
  return trajectory;
}

}  // namespace ddvnb
