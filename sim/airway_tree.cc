#include "sim/airway_tree.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/error.h"

namespace ddvnb {

Eigen::Vector3d NearestOnSegment(const Eigen::Vector3d& point, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((point - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

double DistanceToSegment(const Eigen::Vector3d& point, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (point - NearestOnSegment(point, a, b)).norm();
}

double Branch::AxisLength() const {
  if (polyline.size() < 2) return Length();
  double length = 0;
  for (size_t i = 1; i < polyline.size(); ++i) length += (polyline[i].position_mm - polyline[i - 1].position_mm).norm();
  return length;
}

std::vector<CenterlinePoint> Branch::AxisPoints() const {
  if (polyline.size() >= 2) return polyline;
  return {{start_mm, radius_mm}, {end_mm, radius_mm}};
}

Branch::AxisProjection Branch::Project(const Eigen::Vector3d& point_mm) const {
  const auto on_segment = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb, double arc0) {
    const Eigen::Vector3d ab = b - a;
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0 ? std::clamp((point_mm - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    AxisProjection projection;
    projection.axis_point_mm = a + t * ab;
    projection.arc_mm = arc0 + t * std::sqrt(length2);
    projection.distance_mm = (point_mm - projection.axis_point_mm).norm();
    projection.radius_mm = (1 - t) * ra + t * rb;
    return projection;
  };
  if (polyline.size() < 2) return on_segment(start_mm, end_mm, radius_mm, radius_mm, 0);
  AxisProjection best;
  best.distance_mm = std::numeric_limits<double>::infinity();
  double arc = 0;
  for (size_t i = 1; i < polyline.size(); ++i) {
    const CenterlinePoint &a = polyline[i - 1], &b = polyline[i];
    const AxisProjection candidate = on_segment(a.position_mm, b.position_mm, a.radius_mm, b.radius_mm, arc);
    // Nearest to the wall from inside: a point where two segments meet belongs to the one it is deeper in.
    if (candidate.distance_mm - candidate.radius_mm < best.distance_mm - best.radius_mm) best = candidate;
    arc += (b.position_mm - a.position_mm).norm();
  }
  return best;
}

namespace {
// The polyline segment holding `arc_mm` and the arc where it starts.
size_t SegmentAt(const std::vector<CenterlinePoint>& polyline, double arc_mm, double* segment_start_mm) {
  double arc = 0;
  for (size_t i = 1; i < polyline.size(); ++i) {
    const double length = (polyline[i].position_mm - polyline[i - 1].position_mm).norm();
    if (arc + length >= arc_mm || i + 1 == polyline.size()) {
      *segment_start_mm = arc;
      return i;
    }
    arc += length;
  }
  *segment_start_mm = 0;
  return 1;
}
}  // namespace

Eigen::Vector3d Branch::AxisPoint(double arc_mm) const {
  if (polyline.size() < 2) return start_mm + std::clamp(arc_mm, 0.0, Length()) * Direction();
  double segment_start = 0;
  const size_t i = SegmentAt(polyline, arc_mm, &segment_start);
  const Eigen::Vector3d &a = polyline[i - 1].position_mm, &b = polyline[i].position_mm;
  const double length = (b - a).norm();
  const double t = length > 0 ? std::clamp((arc_mm - segment_start) / length, 0.0, 1.0) : 0.0;
  return a + t * (b - a);
}

Eigen::Vector3d Branch::AxisDirection(double arc_mm) const {
  if (polyline.size() < 2) return Direction();
  double segment_start = 0;
  const size_t i = SegmentAt(polyline, arc_mm, &segment_start);
  return (polyline[i].position_mm - polyline[i - 1].position_mm).normalized();
}

void AirwayTree::Check(const std::string& source) const {
  if (branches.empty()) throw Error(Cat(source, ": airway has no branches"));
  const int n = static_cast<int>(branches.size());
  for (int i = 0; i < n; ++i) {
    const Branch& b = branches[i];
    if (b.id != i) throw Error(Cat(source, ": branch ", i, " has id ", b.id, " (ids must be 0..", n - 1, ")"));
    if ((i == 0) != (b.parent < 0))
      throw Error(Cat(source, ": branch ", i, (i == 0 ? " (the trachea) must have no parent" : " has no parent")));
    if (b.parent >= n || b.parent >= i)
      throw Error(Cat(source, ": branch ", i, " has parent ", b.parent, " (parents must come first)"));
    if (!(std::isfinite(b.radius_mm) && b.radius_mm > 0))
      throw Error(Cat(source, ": branch ", i, " radius must be > 0 (got ", b.radius_mm, ")"));
    if (!b.start_mm.allFinite() || !b.end_mm.allFinite() || !(b.Length() > 0))
      throw Error(Cat(source, ": branch ", i, " must have finite, distinct start and end points"));
    for (int child : b.children)
      if (child <= 0 || child >= n || branches[child].parent != i)
        throw Error(Cat(source, ": branch ", i, " lists child ", child, " whose parent is not ", i));
  }
  for (int i = 1; i < n; ++i) {
    const auto& siblings = branches[branches[i].parent].children;
    if (std::find(siblings.begin(), siblings.end(), i) == siblings.end())
      throw Error(Cat(source, ": branch ", i, " is missing from its parent's children"));
  }
}

std::vector<int> AirwayTree::Leaves() const {
  std::vector<int> leaves;
  for (const Branch& b : branches)
    if (b.children.empty()) leaves.push_back(b.id);
  return leaves;
}

std::vector<int> AirwayTree::RouteTo(int branch_id) const {
  if (branch_id < 0 || branch_id >= static_cast<int>(branches.size()))
    throw Error(Cat("airway: no branch ", branch_id, " (the tree has ", branches.size(), ")"));
  std::vector<int> route;
  for (int id = branch_id; id >= 0; id = branches[id].parent) route.insert(route.begin(), id);
  return route;
}

int AirwayTree::MaxGeneration() const {
  int generation = 0;
  for (const Branch& b : branches) generation = std::max(generation, b.generation);
  return generation;
}

double AirwayTree::SignedDistance(const Eigen::Vector3d& point) const {
  double distance = std::numeric_limits<double>::infinity();
  for (const Branch& b : branches) {
    const Branch::AxisProjection projection = b.Project(point);
    distance = std::min(distance, projection.distance_mm - projection.radius_mm);
  }
  return distance;
}

int AirwayTree::BranchAt(const Eigen::Vector3d& point) const {
  int nearest = 0;
  double distance = std::numeric_limits<double>::infinity();
  for (const Branch& b : branches) {
    const Branch::AxisProjection projection = b.Project(point);
    const double d = projection.distance_mm - projection.radius_mm;
    if (d < distance) distance = d, nearest = b.id;
  }
  return nearest;
}

Eigen::Vector3d AirwayTree::KeepInside(const Eigen::Vector3d& point, double margin_mm) const {
  if (branches.empty() || SignedDistance(point) <= -margin_mm) return point;
  const Branch::AxisProjection nearest = branches[BranchAt(point)].Project(point);
  const Eigen::Vector3d off_axis = point - nearest.axis_point_mm;
  const double allowed = std::max(0.0, nearest.radius_mm - margin_mm);
  return off_axis.norm() > allowed ? Eigen::Vector3d(nearest.axis_point_mm + off_axis.normalized() * allowed) : point;
}

std::optional<Eigen::Vector3d> PosteriorDirection(const AirwayTree& tree) {
  tree.Check("airway");
  const Branch& trachea = tree.branches[0];
  for (int child : trachea.children) {
    const Branch& branch = tree.branches.at(child);
    if (branch.lobe != "LMB") continue;
    const Eigen::Vector3d down = trachea.Direction();
    const Eigen::Vector3d left = branch.Direction() - branch.Direction().dot(down) * down;
    if (left.norm() < 1e-6) return std::nullopt;
    return Eigen::Vector3d((-down).cross(left).normalized());
  }
  return std::nullopt;
}

Eigen::Vector3d PosteriorAxis(const AirwayTree& tree) {
  const std::optional<Eigen::Vector3d> anatomy = PosteriorDirection(tree);
  if (!anatomy) return Eigen::Vector3d::UnitY();
  Eigen::Index axis = 0;
  anatomy->cwiseAbs().maxCoeff(&axis);
  return Eigen::Vector3d::Unit(axis) * ((*anatomy)[axis] < 0 ? -1 : 1);
}

const std::vector<std::string>& GenerationGroupNames() {
  static const std::vector<std::string> names = {"trachea (0)", "1-2", "3-4", "5+"};
  return names;
}

std::vector<int> GenerationGroups(const AirwayTree& tree, const Trajectory& poses) {
  std::vector<int> groups;
  for (const StampedPose& pose : poses) {
    const int generation = tree.branches[tree.BranchAt(pose.world_from_cam.translation())].generation;
    groups.push_back(generation == 0 ? 0 : generation <= 2 ? 1 : generation <= 4 ? 2 : 3);
  }
  return groups;
}

namespace {
YAML::Node VectorNode(const Eigen::Vector3d& v) {
  YAML::Node node(YAML::NodeType::Sequence);
  for (int k = 0; k < 3; ++k) node.push_back(v[k]);
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}
}  // namespace

void SaveCenterline(const AirwayTree& tree, const std::string& path) {
  YAML::Node root;
  root["units"] = "mm";
  for (const Branch& b : tree.branches) {
    YAML::Node node;
    node["id"] = b.id;
    node["parent"] = b.parent;
    YAML::Node children(YAML::NodeType::Sequence);
    for (int c : b.children) children.push_back(c);
    children.SetStyle(YAML::EmitterStyle::Flow);
    node["children"] = children;
    node["start"] = VectorNode(b.start_mm);
    node["end"] = VectorNode(b.end_mm);
    node["radius"] = b.radius_mm;
    node["generation"] = b.generation;
    node["lobe"] = b.lobe;
    if (!b.polyline.empty()) {
      YAML::Node polyline(YAML::NodeType::Sequence);
      for (const CenterlinePoint& point : b.polyline) {
        YAML::Node row = VectorNode(point.position_mm);
        row.push_back(point.radius_mm);
        polyline.push_back(row);
      }
      node["polyline"] = polyline;
    }
    root["branches"].push_back(node);
  }
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << root;
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

AirwayTree LoadCenterline(const std::string& path) {
  const ConfigReader reader = ConfigReader::FromFile(path);
  reader.Get<std::string>("units", "mm");
  const YAML::Node list = reader.Get<YAML::Node>("branches");
  if (!list.IsSequence()) throw Error(Cat(path, ": 'branches' must be a list"));
  AirwayTree tree;
  for (size_t i = 0; i < list.size(); ++i) {
    const ConfigReader branch =
        ConfigReader::FromString(YAML::Dump(list[i]), Cat(path, ": branches[", i, "]"));
    Branch b;
    b.id = branch.Get<int>("id");
    b.parent = branch.Get<int>("parent");
    b.children = branch.Get<std::vector<int>>("children");
    const auto start = branch.Get<std::vector<double>>("start"), end = branch.Get<std::vector<double>>("end");
    if (start.size() != 3 || end.size() != 3) throw Error(Cat(path, ": branches[", i, "] start/end need 3 numbers"));
    b.start_mm = Eigen::Vector3d(start[0], start[1], start[2]);
    b.end_mm = Eigen::Vector3d(end[0], end[1], end[2]);
    b.radius_mm = branch.Get<double>("radius");
    b.generation = branch.Get<int>("generation");
    b.lobe = branch.Get<std::string>("lobe", "");
    for (const std::vector<double>& row : branch.Get<std::vector<std::vector<double>>>("polyline", {})) {
      if (row.size() != 4 || !std::isfinite(row[0] + row[1] + row[2] + row[3]) || !(row[3] > 0))
        throw Error(Cat(path, ": branches[", i, "].polyline: each point needs x, y, z and a radius > 0"));
      b.polyline.push_back({Eigen::Vector3d(row[0], row[1], row[2]), row[3]});
    }
    branch.CheckNoUnknownKeys();
    tree.branches.push_back(b);
  }
  reader.CheckNoUnknownKeys();
  tree.Check(path);
  return tree;
}

void SaveCenterlineCsv(const AirwayTree& tree, const std::string& path) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "branch,parent,generation,lobe,x,y,z,radius\n";
  for (const Branch& b : tree.branches) {
    std::vector<CenterlinePoint> points = b.polyline;
    if (points.empty()) {
      const int segments = std::max(1, int(std::ceil(b.Length())));
      for (int k = 0; k <= segments; ++k)
        points.push_back({b.start_mm + (b.end_mm - b.start_mm) * (double(k) / segments), b.radius_mm});
    }
    for (const CenterlinePoint& p : points)
      csv << b.id << ',' << b.parent << ',' << b.generation << ',' << b.lobe << ',' << p.position_mm.x() << ','
          << p.position_mm.y() << ',' << p.position_mm.z() << ',' << p.radius_mm << '\n';
  }
  WriteFileAtomically(path, csv.str());
}

}  // namespace ddvnb
