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

// Knots along a branch after `from`, up to `trim_mm` short of its end: thirds of a straight branch (they keep the
// spline straight along it and bend it only near junctions), a curved branch's axis every 4 mm or so beyond where
// `from` lies along it (a procedure's first point is start_depth_mm down the trachea: knots before it would turn the
// scope back towards the entry).
std::vector<CenterlinePoint> AxisKnots(const Branch& b, const Eigen::Vector3d& from, double trim_mm) {
  std::vector<CenterlinePoint> knots;
  if (b.polyline.size() < 2) {
    const Eigen::Vector3d end = b.end_mm - b.Direction() * trim_mm;
    for (double f : {1.0 / 3, 2.0 / 3, 1.0}) knots.push_back({from + f * (end - from), b.radius_mm});
    return knots;
  }
  std::vector<double> arc(b.polyline.size(), 0);
  for (size_t i = 1; i < arc.size(); ++i)
    arc[i] = arc[i - 1] + (b.polyline[i].position_mm - b.polyline[i - 1].position_mm).norm();
  const double length = std::max(arc.back() - trim_mm, 0.5 * arc.back());
  const double first = std::clamp(b.Project(from).arc_mm, 0.0, 0.99 * length);
  const int spans = std::max(3, int(std::round((length - first) / 4.0)));
  for (int k = 1, i = 0; k <= spans; ++k) {
    const double s = first + (length - first) * k / spans;
    while (i + 2 < int(arc.size()) && arc[i + 1] < s) ++i;
    const double t = std::clamp((s - arc[i]) / std::max(arc[i + 1] - arc[i], 1e-9), 0.0, 1.0);
    knots.push_back({(1 - t) * b.polyline[i].position_mm + t * b.polyline[i + 1].position_mm,
                     std::min(b.polyline[i].radius_mm, b.polyline[i + 1].radius_mm)});
  }
  return knots;
}

// The route's centreline: a Catmull-Rom spline through the branch junctions (and a curved branch's axis), sampled
// by arc length.
class Centerline {
 public:
  Centerline(const AirwayTree& tree, const std::vector<int>& route, double start_depth_mm) {
    const Branch& trachea = tree.branches[route.front()];
    std::vector<Eigen::Vector3d> knots{trachea.start_mm + trachea.Direction() * start_depth_mm};
    std::vector<double> knot_radius{trachea.radius_mm};
    for (size_t i = 0; i < route.size(); ++i) {
      const Branch& b = tree.branches[route[i]];
      // The last branch ends one radius short of its closed tip.
      const double trim = i + 1 == route.size() ? std::min(b.radius_mm, 0.4 * b.Length()) : 0.0;
      for (const CenterlinePoint& knot : AxisKnots(b, knots.back(), trim)) {
        knots.push_back(knot.position_mm);
        knot_radius.push_back(knot.radius_mm);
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

// The route to `target`, cut before the first branch the scope cannot enter.
std::vector<int> ReachableRoute(const AirwayTree& tree, int target, double min_radius_mm) {
  std::vector<int> route = tree.RouteTo(target);
  for (size_t i = 1; i < route.size(); ++i)
    if (tree.branches[route[i]].radius_mm < min_radius_mm) {
      route.resize(i);
      break;
    }
  return route;
}

// The lung of a branch: its main bronchus (the trachea's child it descends from), -1 for the trachea. Lobe names
// are not needed, so that a branch table without them still has two lungs.
int Lung(const AirwayTree& tree, int branch) {
  const std::vector<int> route = tree.RouteTo(branch);
  return route.size() > 1 ? route[1] : -1;
}

// A random target: of the options' generation, or the deepest one the scope reaches, among the ends of reachable
// routes on `side`, in another lung than `other_than_lung` (and never one of `visited`) where there is one.
int PickTarget(const AirwayTree& tree, const PathOptions& options, const std::string& side, int other_than_lung,
               const std::vector<int>& visited, std::mt19937_64& rng) {
  std::vector<int> ends;
  for (int leaf : tree.Leaves()) {
    const int end = ReachableRoute(tree, leaf, options.wall_margin_mm + options.scope_clearance_mm).back();
    if (std::find(ends.begin(), ends.end(), end) == ends.end() &&
        std::find(visited.begin(), visited.end(), end) == visited.end() && OnSide(tree.branches[end], side))
      ends.push_back(end);
  }
  std::sort(ends.begin(), ends.end());  // deterministic whatever the leaves' order
  std::vector<int> other_lung;
  for (int end : ends)
    if (Lung(tree, end) != other_than_lung && Lung(tree, end) >= 0) other_lung.push_back(end);
  if (!other_lung.empty()) ends = other_lung;
  if (ends.empty()) return -1;
  int deepest = 0;
  for (int end : ends) deepest = std::max(deepest, tree.branches[end].generation);
  const int wanted = std::min(options.target_generation, deepest);
  std::vector<int> candidates;
  for (int end : ends)
    if (tree.branches[end].generation >= wanted) candidates.push_back(end);
  return candidates[std::uniform_int_distribution<size_t>(0, candidates.size() - 1)(rng)];
}

// The noise a procedure's motion is drawn from, shared by its legs so that two legs agree where their routes do.
struct MotionNoise {
  explicit MotionNoise(std::mt19937_64& rng)
      : speed(rng), wander_x(rng), wander_y(rng), yaw(rng), pitch(rng), roll(rng) {}
  Noise1d speed, wander_x, wander_y, yaw, pitch, roll;
};

// One leg of a procedure: the scope on one route, at the centreline plus a smooth off-axis wander in a frame
// transported along it, scaled down where it would break the wall margin. The scale is a moving average of a
// running minimum, so it never exceeds the safe one at any point and changes smoothly.
class Leg {
 public:
  Leg(const AirwayTree& tree, std::vector<int> route, const PathOptions& options, const MotionNoise& noise)
      : route_(std::move(route)), line_(tree, route_, options.start_depth_mm), look_ahead_mm_(options.look_ahead_mm) {
    samples_ = int(line_.Length() / kStep) + 2;
    wander_.resize(samples_);
    safe_scale_.resize(samples_);
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitY();
    for (int k = 0; k < samples_; ++k) {
      const double sk = std::min(k * kStep, line_.Length());
      const Eigen::Vector3d tangent = line_.Tangent(sk);
      e1 = (e1 - e1.dot(tangent) * tangent).normalized();
      const Eigen::Vector3d e2 = tangent.cross(e1);
      const double free_radius = std::max(0.0, line_.Radius(sk) - options.wall_margin_mm);
      wander_[k] = options.lateral_wander * free_radius *
                   (noise.wander_x(sk / 15.0) * e1 + noise.wander_y(sk / 15.0 + 100) * e2) / std::sqrt(2.0);
      safe_scale_[k] = 0;
      for (double scale : {1.0, 0.5, 0.25, 0.125})
        if (tree.SignedDistance(line_.Point(sk) + scale * wander_[k]) <= -options.wall_margin_mm) {
          safe_scale_[k] = scale;
          break;
        }
    }
    safe_scale_ = Filter(Filter(safe_scale_, int(10 / kStep), true), int(5 / kStep), false);
  }

  const std::vector<int>& Route() const { return route_; }
  const Centerline& Line() const { return line_; }
  Eigen::Vector3d Offset(double s) const {
    const double x = std::clamp(s / kStep, 0.0, double(samples_ - 1));
    const int k = std::min(int(x), samples_ - 2);
    const double t = x - k;
    return (1 - t) * safe_scale_[k] * wander_[k] + t * safe_scale_[k + 1] * wander_[k + 1];
  }
  Eigen::Vector3d Position(double s) const { return line_.Point(s) + Offset(s); }
  // The point the camera looks at: the path look_ahead_mm ahead, straight on along the last tangent past the end.
  Eigen::Vector3d LookAt(double s) const {
    const double ahead_s = s + look_ahead_mm_;
    return line_.Point(std::min(ahead_s, line_.Length())) +
           std::max(0.0, ahead_s - line_.Length()) * line_.Tangent(line_.Length()) + Offset(s) * 0.5;
  }

 private:
  static constexpr double kStep = 0.5;  // mm
  std::vector<double> Filter(const std::vector<double>& in, int radius, bool minimum) const {
    std::vector<double> out(in.size());
    for (int k = 0; k < samples_; ++k) {
      double acc = minimum ? 1.0 : 0.0;
      int count = 0;
      for (int q = std::max(0, k - radius); q <= std::min(samples_ - 1, k + radius); ++q, ++count)
        acc = minimum ? std::min(acc, in[q]) : acc + in[q];
      out[k] = minimum ? acc : acc / count;
    }
    return out;
  }

  std::vector<int> route_;
  Centerline line_;
  double look_ahead_mm_;
  int samples_ = 0;
  std::vector<Eigen::Vector3d> wander_;
  std::vector<double> safe_scale_;
};

// Where the scope, withdrawn along `from`, turns into `to`: the deepest point of their shared part above the carina
// where both legs put the scope at the same place looking at the same point, so that the switch is seamless.
double SwitchArc(const Leg& from, const Leg& to) {
  size_t shared = 0;
  while (shared < from.Route().size() && shared < to.Route().size() && from.Route()[shared] == to.Route()[shared])
    ++shared;
  const std::vector<double>& junctions = from.Line().JunctionArcs();
  double s = shared >= 1 && shared - 1 < junctions.size() ? junctions[shared - 1] : from.Line().Length();
  constexpr double kSame = 1e-3;  // mm
  for (; s > 0; s -= 0.25)
    if ((from.Position(s) - to.Position(s)).norm() < kSame && (from.LookAt(s) - to.LookAt(s)).norm() < kSame) break;
  return std::max(s, 0.0);
}

// Where the scope is at a frame: on which leg, at what arc length.
struct ScopeAt {
  int leg = 0;
  double s = 0;
};

}  // namespace

void PathOptions::Check(const std::string& context) const {
  CheckOption(frames >= 0 && frames <= kMaxPathFrames, context, "frames",
              Cat("must be 0 (the whole procedure) or in [1, ", kMaxPathFrames, "] (", kMaxPathFrames,
                  " frames are over 9 hours at 30 fps)"),
              frames);
  CheckOption(targets >= 1 && targets <= 64, context, "targets", "must be in [1, 64]", targets);
  CheckOption(target_generation >= 0, context, "target_generation", "must be >= 0", target_generation);
  CheckOption(std::isfinite(target_pause_s) && target_pause_s >= 0, context, "target_pause_s", "must be >= 0",
              target_pause_s);
  CheckOption(target_branch >= -1, context, "target_branch", "must be a branch id, or -1 for a random one",
              target_branch);
  CheckOption(side == "any" || side == "right" || side == "left", context, "side", "must be any, right or left", side);
  CheckOption(std::isfinite(fps) && fps > 0, context, "fps", "must be > 0", fps);
  CheckOption(speed_min_mm_s >= 0 && speed_min_mm_s <= speed_max_mm_s && speed_max_mm_s > 0, context, "speed_mm_s",
              "must be a range 0 <= min <= max with max > 0", speed_min_mm_s);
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
  o.targets = s.Get<int>("targets", o.targets);
  o.target_branch = s.Get<int>("target_branch", o.target_branch);
  o.target_generation = s.Get<int>("target_generation", o.target_generation);
  o.target_pause_s = s.Get<double>("target_pause_s", o.target_pause_s);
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
  std::string targets;
  for (size_t k = 0; k < routes.size(); ++k) {
    const bool cut = k < requested_targets.size() && routes[k].back() != requested_targets[k];
    targets += Cat(k ? ", " : "", routes[k].back(), cut ? Cat(" (for ", requested_targets[k], ", too narrow beyond)") : "");
  }
  return Cat("path: ", frames, " frames", whole_procedure ? " (the whole procedure)" : " (truncated)", ", targets ",
             targets, ", ", targets_reached, " reached, deepest generation ", deepest_generation, ", travelled ",
             travelled_mm, " mm (", withdrawn_mm, " withdrawn), min wall clearance ", min_wall_clearance_mm, " mm, ",
             pauses, " pauses, ", backups, " back-ups");
}

Trajectory PlanPath(const AirwayTree& tree, const PathOptions& options, uint64_t seed, PathSummary* summary) {
  options.Check();
  tree.Check("airway");
  std::mt19937_64 rng(seed);
  const double min_radius_mm = options.wall_margin_mm + options.scope_clearance_mm;

  // The targets: the first one given or drawn on `side`, each next one in another lung than the one before.
  std::vector<int> requested, reached;
  for (int k = 0; k < options.targets; ++k) {
    const int previous_lung = reached.empty() ? -2 : Lung(tree, reached.back());
    const int target = k == 0 && options.target_branch >= 0
                           ? options.target_branch
                           : PickTarget(tree, options, k == 0 ? options.side : "any", previous_lung, reached, rng);
    if (target < 0) {
      if (k == 0) throw Error(Cat("path: the airway has no branch in the ", options.side, " lung (lobes unknown?)"));
      break;  // every reachable end has been visited
    }
    requested.push_back(target);
    reached.push_back(ReachableRoute(tree, target, min_radius_mm).back());
  }
  const MotionNoise noise(rng);
  std::vector<Leg> legs;
  for (int target : requested) legs.emplace_back(tree, ReachableRoute(tree, target, min_radius_mm), options, noise);
  // Each leg is entered where the last one was left; the last is withdrawn to the start.
  std::vector<double> entry(legs.size(), 0.0), exit(legs.size(), 0.0);
  for (size_t k = 0; k + 1 < legs.size(); ++k) entry[k + 1] = exit[k] = SwitchArc(legs[k], legs[k + 1]);

  // Arc-length position per frame, from a speed that wanders smoothly: in along each leg with pauses and back-ups
  // at the carinas, a pause at its target, and out to where the next leg turns off, as the hand drives the scope.
  std::uniform_real_distribution<double> unit(0, 1);
  const double dt = 1 / options.fps;
  const size_t cap = options.frames > 0 ? size_t(options.frames) : size_t(kMaxPathFrames);
  std::vector<ScopeAt> schedule;
  double velocity = 0, withdrawn_mm = 0;
  int pauses = 0, backups = 0, targets_reached = 0;
  const auto add = [&](int leg, double s) {
    if (schedule.size() >= cap) return false;
    schedule.push_back({leg, s});
    return true;
  };
  const auto cruise_speed = [&] {
    return options.speed_min_mm_s + (options.speed_max_mm_s - options.speed_min_mm_s) *
                                        (0.5 + 0.5 * noise.speed(schedule.size() * dt / 2.0));
  };
  const auto steer = [&](double target_velocity) {  // the hand's inertia
    velocity += (target_velocity - velocity) * std::min(1.0, dt / 0.25);
  };
  bool ended = false;
  size_t legs_started = 0;
  for (size_t k = 0; k < legs.size() && !ended; ++k) {
    legs_started = k + 1;
    const Centerline& line = legs[k].Line();
    const std::vector<double>& junctions = line.JunctionArcs();
    double s = entry[k], pause_left = 0, backup_left = 0;
    size_t next_junction = 0;
    while (next_junction < junctions.size() && junctions[next_junction] - 2.0 <= s) ++next_junction;
    while (s < line.Length() && !ended) {
      ended = !add(int(k), s);
      double target_speed = cruise_speed();
      if (pause_left > 0) {
        pause_left -= dt;
        target_speed = 0;
      } else if (backup_left > 0) {
        target_speed = -0.5 * target_speed;
      }
      steer(target_speed);
      s = std::max(0.0, s + velocity * dt);
      if (backup_left > 0 && velocity < 0) backup_left = std::max(0.0, backup_left + velocity * dt);
      if (next_junction < junctions.size() && s >= junctions[next_junction] - 2.0) {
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
    }
    if (ended) break;
    ++targets_reached;
    s = line.Length();
    velocity = 0;
    const int pause_frames = int(std::ceil(options.target_pause_s * (0.75 + 0.5 * unit(rng)) * options.fps));
    for (int i = 0; i < pause_frames && !ended; ++i) ended = !add(int(k), s);
    while (s > exit[k] && !ended) {
      ended = !add(int(k), s);
      steer(-cruise_speed());
      const double step = std::max(velocity * dt, exit[k] - s);
      s += step;
      withdrawn_mm -= step;
    }
    velocity = 0;  // at the carina the hand stops and turns toward the next lung
  }
  if (!ended) ended = !add(int(legs.size()) - 1, 0.0);
  if (options.frames == 0 && schedule.size() >= cap)
    throw Error(Cat("path: the whole procedure needs more than ", kMaxPathFrames, " frames (speed_mm_s too low?)"));

  // Orientation: look ahead along the path, with tremor and roll.
  const int n = int(schedule.size());
  Trajectory trajectory(n);
  Eigen::Vector3d up_reference = PosteriorAxis(tree);  // the image's down; parallel-transported over the frames
  double min_clearance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Leg& leg = legs[schedule[i].leg];
    const double si = schedule[i].s;
    const Eigen::Vector3d position = leg.Position(si);
    min_clearance = std::min(min_clearance, -tree.SignedDistance(position));
    const Eigen::Vector3d ahead = leg.LookAt(si);
    Eigen::Vector3d z_axis = (ahead - position).norm() > 1e-3 ? (ahead - position).normalized() : leg.Line().Tangent(si);
    const double time = i * dt;
    const Eigen::Vector3d y_axis0 = (up_reference - up_reference.dot(z_axis) * z_axis).normalized();
    const Eigen::Vector3d x_axis0 = y_axis0.cross(z_axis);
    z_axis = (Eigen::AngleAxisd(options.jitter_deg * kDeg * noise.yaw(time * 1.5), y_axis0) *
              Eigen::AngleAxisd(options.jitter_deg * kDeg * noise.pitch(time * 1.5), x_axis0) * z_axis)
                 .normalized();
    Eigen::Vector3d y_axis = (up_reference - up_reference.dot(z_axis) * z_axis).normalized();
    up_reference = y_axis;  // parallel transport: no flips, whatever the path does
    y_axis = Eigen::AngleAxisd(options.roll_deg * kDeg * noise.roll(time / 3.0), z_axis) * y_axis;
    Eigen::Matrix3d rotation;
    rotation.col(0) = y_axis.cross(z_axis);
    rotation.col(1) = y_axis;
    rotation.col(2) = z_axis;
    trajectory[i].timestamp_s = time;
    trajectory[i].world_from_cam.linear() = rotation;
    trajectory[i].world_from_cam.translation() = position;
  }
  if (summary) {
    *summary = PathSummary();
    for (size_t k = 0; k < legs_started; ++k) summary->routes.push_back(legs[k].Route());
    summary->requested_targets = requested;
    summary->frames = n;
    summary->whole_procedure = !ended;
    for (int i = 1; i < n; ++i)
      summary->travelled_mm += (trajectory[i].world_from_cam.translation() - trajectory[i - 1].world_from_cam.translation()).norm();
    summary->withdrawn_mm = withdrawn_mm;
    summary->min_wall_clearance_mm = min_clearance;
    summary->pauses = pauses;
    summary->backups = backups;
    summary->targets_reached = targets_reached;
    for (int k = 0; k < targets_reached; ++k)
      summary->deepest_generation = std::max(summary->deepest_generation, tree.branches[legs[k].Route().back()].generation);
  }
  return trajectory;
}

Trajectory PlanStarts(const AirwayTree& tree, const PathOptions& options, int count, double from_mm, double to_mm,
                      uint64_t seed) {
  tree.Check("airway");
  const double deepest_mm = tree.branches.front().Length() - 10;
  if (count < 1 || count > kMaxPathFrames)
    throw Error(Cat("starts: ", count, " starts (must be in [1, ", kMaxPathFrames, "])"));
  if (!(from_mm >= 0 && from_mm <= to_mm && to_mm <= deepest_mm))
    throw Error(Cat("starts: from ", from_mm, " to ", to_mm, " mm below the trachea's entry (must be 0 <= from <= ",
                    "to <= ", deepest_mm, ", 10 mm short of this airway's carina)"));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> depth_mm(from_mm, to_mm);
  PathOptions first = options;
  first.frames = 1;
  Trajectory starts;
  for (int k = 0; k < count; ++k) {
    first.start_depth_mm = depth_mm(rng);
    StampedPose start = PlanPath(tree, first, rng()).front();
    start.timestamp_s = k / options.fps;
    starts.push_back(start);
  }
  return starts;
}

}  // namespace ddvnb
