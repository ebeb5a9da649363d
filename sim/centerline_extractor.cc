#include "sim/centerline_extractor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>

#include "core/config.h"
#include "core/error.h"
#include "sim/distance_transform.h"
#include "sim/mesh_voxelizer.h"

namespace ddvnb {
namespace {

// The lumen as a graph: its voxels, their 26 neighbours, and the distance to the wall at each.
class Lumen {
 public:
  Lumen(const VoxelGrid<uint8_t>& inside, const VoxelGrid<float>& distance) : distance_(distance) {
    node_of_.assign(size_t(inside.Size()), -1);
    for (int64_t i = 0; i < inside.Size(); ++i)
      if (inside.values[i]) {
        node_of_[i] = static_cast<int>(voxel_of_.size());
        voxel_of_.push_back(i);
      }
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx || dy || dz) {
            offsets_.push_back((int64_t(dz) * inside.ny + dy) * inside.nx + dx);
            step_mm_.push_back(inside.voxel_mm * std::sqrt(double(dx * dx + dy * dy + dz * dz)));
          }
  }

  int Nodes() const { return static_cast<int>(voxel_of_.size()); }
  double VoxelMm() const { return distance_.voxel_mm; }
  Eigen::Vector3d Position(int node) const { return distance_.Point(voxel_of_[node]); }
  // The distance from the node's centre to the nearest voxel outside: the lumen's radius there, plus half a voxel.
  double Clearance(int node) const { return distance_.values[voxel_of_[node]]; }
  // The clearance interpolated between voxel centres: the lumen's radius at a point of its axis.
  double ClearanceAt(const Eigen::Vector3d& point_mm) const {
    const Eigen::Vector3d u = (point_mm - distance_.origin_mm) / distance_.voxel_mm;
    const Eigen::Vector3i base = u.array().floor().cast<int>();
    const Eigen::Vector3d t = u - base.cast<double>();
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3i v = base + Eigen::Vector3i(c & 1, (c >> 1) & 1, (c >> 2) & 1);
      if (!distance_.Contains(v)) continue;
      sum += distance_.values[distance_.Index(v.x(), v.y(), v.z())] * (c & 1 ? t.x() : 1 - t.x()) *
             (c & 2 ? t.y() : 1 - t.y()) * (c & 4 ? t.z() : 1 - t.z());
    }
    return sum;
  }

  template <typename Visit>
  void ForNeighbours(int node, Visit visit) const {
    const int64_t voxel = voxel_of_[node];
    for (size_t k = 0; k < offsets_.size(); ++k) {
      const int64_t neighbour = voxel + offsets_[k];
      if (neighbour < 0 || neighbour >= int64_t(node_of_.size())) continue;
      const int other = node_of_[neighbour];
      if (other >= 0) visit(other, step_mm_[k]);
    }
  }

  // Lumen nodes whose centres lie within `radius_mm` of `centre_mm`.
  template <typename Visit>
  void ForBall(const Eigen::Vector3d& centre_mm, double radius_mm, Visit visit) const {
    const Eigen::Vector3i c = distance_.Nearest(centre_mm);
    const int reach = int(std::ceil(radius_mm / distance_.voxel_mm));
    for (int z = std::max(0, c.z() - reach); z <= std::min(distance_.nz - 1, c.z() + reach); ++z)
      for (int y = std::max(0, c.y() - reach); y <= std::min(distance_.ny - 1, c.y() + reach); ++y)
        for (int x = std::max(0, c.x() - reach); x <= std::min(distance_.nx - 1, c.x() + reach); ++x) {
          const int node = node_of_[distance_.Index(x, y, z)];
          if (node >= 0 && (distance_.Point(x, y, z) - centre_mm).squaredNorm() <= radius_mm * radius_mm) visit(node);
        }
  }

  // Shortest paths from `source` where a step into a node costs its length times weight(node).
  void ShortestPaths(int source, const std::function<double(int)>& weight, std::vector<double>* cost,
                     std::vector<int>* parent) const {
    cost->assign(voxel_of_.size(), std::numeric_limits<double>::infinity());
    parent->assign(voxel_of_.size(), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    (*cost)[source] = 0;
    queue.push({0, source});
    while (!queue.empty()) {
      const double c = queue.top().first;
      const int node = queue.top().second;
      queue.pop();
      if (c > (*cost)[node]) continue;
      ForNeighbours(node, [&](int other, double step) {
        const double next = c + step * weight(other);
        if (next < (*cost)[other]) {
          (*cost)[other] = next;
          (*parent)[other] = node;
          queue.push({next, other});
        }
      });
    }
  }

 private:
  const VoxelGrid<float>& distance_;
  std::vector<int> node_of_;
  std::vector<int64_t> voxel_of_;
  std::vector<int64_t> offsets_;
  std::vector<double> step_mm_;
};

// The voxels of the largest 6-connected piece of the lumen (noise leaves specks inside the wall).
void KeepLargestLumen(VoxelGrid<uint8_t>* inside) {
  std::vector<int> label(size_t(inside->Size()), -1);
  std::vector<int64_t> sizes, stack;
  const int64_t steps[6] = {1, -1, inside->nx, -int64_t(inside->nx), int64_t(inside->nx) * inside->ny,
                            -int64_t(inside->nx) * inside->ny};
  for (int64_t seed = 0; seed < inside->Size(); ++seed) {
    if (!inside->values[seed] || label[seed] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    label[seed] = id;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int64_t v = stack.back();
      stack.pop_back();
      ++sizes[id];
      for (int64_t step : steps) {
        const int64_t w = v + step;
        if (w >= 0 && w < inside->Size() && inside->values[w] && label[w] < 0) {
          label[w] = id;
          stack.push_back(w);
        }
      }
    }
  }
  if (sizes.empty()) return;
  const int largest = int(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  for (int64_t i = 0; i < inside->Size(); ++i) inside->values[i] = label[i] == largest;
}

// The lumen's radius where a path ends: the widest clearance within twice that radius of its tip, grown from
// the tip's own clearance until it holds (a flat cap's farthest voxel sits at its rim, beside the wall).
double EndRadius(const Lumen& lumen, const std::vector<int>& nodes_from_tip) {
  const Eigen::Vector3d tip = lumen.Position(nodes_from_tip.front());
  double radius = lumen.Clearance(nodes_from_tip.front());
  for (;;) {
    double widest = radius;
    for (int node : nodes_from_tip)
      if ((lumen.Position(node) - tip).norm() <= 2 * radius + 4 * lumen.VoxelMm())
        widest = std::max(widest, lumen.Clearance(node));
    if (widest <= radius) return radius;
    radius = widest;
  }
}

// How many nodes from the tip lie in the rounded end of the tube rather than on its axis: those nearer to the tip
// than their own clearance (two at least are kept).
size_t CapLength(const Lumen& lumen, const std::vector<int>& nodes_from_tip) {
  const Eigen::Vector3d tip = lumen.Position(nodes_from_tip.front());
  size_t cap = 0;
  while (cap + 2 < nodes_from_tip.size() &&
         (lumen.Position(nodes_from_tip[cap]) - tip).norm() < lumen.Clearance(nodes_from_tip[cap]))
    ++cap;
  return cap;
}

// A skeleton grown from `root`: every node's skeleton parent, and the paths' far ends.
struct Skeleton {
  std::vector<int> parent;       // the centred shortest-path tree from the root
  std::vector<char> on_skeleton;
  std::vector<int> ends;         // the far end of each accepted path
  int spurs = 0;
};

// With `root_is_an_end`, nothing but the first path leaves the root: what joins there later is the cap beyond it.
Skeleton GrowSkeleton(const Lumen& lumen, int root, bool root_is_an_end, const CenterlineExtractionOptions& options) {
  std::vector<double> from_root, centred_cost;
  std::vector<int> unused, parent;
  lumen.ShortestPaths(root, [](int) { return 1.0; }, &from_root, &unused);
  // A step costs more the nearer it runs to the wall; the cost depends on the ratio of clearances only, so a
  // path keeps to the middle of a 2 mm bronchus as of the trachea.
  lumen.ShortestPaths(root, [&](int node) { return std::pow(1.0 / lumen.Clearance(node), 4); }, &centred_cost, &parent);
  std::vector<int> order(lumen.Nodes());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return from_root[a] > from_root[b]; });
  Skeleton skeleton;
  skeleton.on_skeleton.assign(lumen.Nodes(), 0);
  skeleton.on_skeleton[root] = 1;
  std::vector<char> explained(lumen.Nodes(), 0);
  const auto explain = [&](const std::vector<int>& path) {
    double since_last = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < path.size(); ++i) {
      const double radius = options.cover_radii * lumen.Clearance(path[i]) + lumen.VoxelMm();
      if (i > 0) since_last += (lumen.Position(path[i]) - lumen.Position(path[i - 1])).norm();
      // Balls a quarter radius apart cover the tube as well as one ball at every node.
      if (since_last < 0.25 * radius && i + 1 < path.size()) continue;
      since_last = 0;
      lumen.ForBall(lumen.Position(path[i]), radius, [&](int node) { explained[node] = 1; });
    }
  };
  for (int target : order) {
    if (explained[target] || skeleton.on_skeleton[target] || !std::isfinite(from_root[target])) continue;
    std::vector<int> path;
    int node = target;
    double length = 0;
    while (!skeleton.on_skeleton[node]) {
      path.push_back(node);
      const int up = parent[node];
      length += (lumen.Position(up) - lumen.Position(node)).norm();
      node = up;
    }
    path.push_back(node);  // the junction
    if ((root_is_an_end && node == root && !skeleton.ends.empty()) ||
        length - lumen.Clearance(node) < options.min_branch_length_radii * lumen.Clearance(path[CapLength(lumen, path)])) {
      ++skeleton.spurs;
    } else {
      for (size_t i = 0; i + 1 < path.size(); ++i) skeleton.on_skeleton[path[i]] = 1;
      skeleton.ends.push_back(target);
    }
    explain(path);
    explained[target] = 1;
  }
  skeleton.parent = std::move(parent);
  return skeleton;
}

// The nodes from a path's far end up to (not including) `stop`.
std::vector<int> PathUp(const std::vector<int>& parent, int end, int stop) {
  std::vector<int> nodes;
  for (int node = end; node != stop && node >= 0; node = parent[node]) nodes.push_back(node);
  return nodes;
}

// The trachea's end, on its axis: of the ends of a skeleton grown from `start` (the widest voxel, or the user's point),
// the one whose path keeps the widest lumen all the way (the upper trachea; every other end lies past a bronchus).
int FindTracheaEnd(const Lumen& lumen, int start, const CenterlineExtractionOptions& options) {
  // Every end counts here, however short: the trachea's own end may lie near the widest voxel.
  CenterlineExtractionOptions every_end = options;
  every_end.min_branch_length_radii = 0;
  const Skeleton skeleton = GrowSkeleton(lumen, start, /*root_is_an_end=*/false, every_end);
  std::vector<double> bottleneck;
  for (int end : skeleton.ends) {
    const std::vector<int> nodes = PathUp(skeleton.parent, end, start);
    // The end's own width, and the narrowest lumen past its cap.
    const double end_radius = EndRadius(lumen, nodes);
    double narrowest = end_radius;
    for (int node : nodes)
      if ((lumen.Position(node) - lumen.Position(end)).norm() > 2 * end_radius)
        narrowest = std::min(narrowest, lumen.Clearance(node));
    bottleneck.push_back(narrowest);
  }
  if (bottleneck.empty()) return start;
  // Of the ends as wide as the widest (within a voxel), the farthest: the trachea's end, not a bulge beside it.
  const double widest = *std::max_element(bottleneck.begin(), bottleneck.end());
  int best = -1;
  double best_length = -1;
  for (size_t i = 0; i < skeleton.ends.size(); ++i) {
    const double length = (lumen.Position(skeleton.ends[i]) - lumen.Position(start)).norm();
    if (bottleneck[i] >= widest - lumen.VoxelMm() && length > best_length) best = int(i), best_length = length;
  }
  // The skeleton grows from the axis, 1.5 radii into the tube: from the farthest voxel of a flat cut, at its rim,
  // it would first branch across the cut.
  const std::vector<int> nodes = PathUp(skeleton.parent, skeleton.ends[best], start);
  const double reach = 1.5 * EndRadius(lumen, nodes);
  size_t root = 0;
  while (root + 1 < nodes.size() && (lumen.Position(nodes[root]) - lumen.Position(nodes[0])).norm() < reach) ++root;
  return nodes[root];
}

// A branch as skeleton nodes, from the junction it leaves (or the trachea's end) to its own end or junction.
struct NodeBranch {
  int parent = -1;
  std::vector<int> nodes;
  std::vector<int> children;
};

double PathLength(const Lumen& lumen, const std::vector<int>& nodes) {
  double length = 0;
  for (size_t i = 1; i < nodes.size(); ++i) length += (lumen.Position(nodes[i]) - lumen.Position(nodes[i - 1])).norm();
  return length;
}

// The median of the middle half of `n` values along a branch (its ends lie in a junction's bulge or a cap).
// The upper median of non-empty `values`.
double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

template <typename Value>
double MiddleMedian(size_t n, Value value) {
  std::vector<double> middle;
  for (size_t i = n / 4; i <= 3 * n / 4 && i < n; ++i) middle.push_back(value(i));
  return Median(std::move(middle));
}

double MedianRadius(const Lumen& lumen, const std::vector<int>& nodes) {
  return MiddleMedian(nodes.size(), [&](size_t i) { return lumen.Clearance(nodes[i]); });
}

std::vector<NodeBranch> SplitAtJunctions(const Lumen& lumen, const Skeleton& skeleton, int root) {
  std::vector<std::vector<int>> children(lumen.Nodes());
  for (int node = 0; node < lumen.Nodes(); ++node)
    if (skeleton.on_skeleton[node] && node != root) children[skeleton.parent[node]].push_back(node);
  std::vector<NodeBranch> branches(1);
  branches[0].nodes = {root};
  for (size_t b = 0; b < branches.size(); ++b) {
    int node = branches[b].nodes.back();
    while (children[node].size() == 1) {
      node = children[node][0];
      branches[b].nodes.push_back(node);
    }
    for (int child : children[node]) {
      NodeBranch next;
      next.parent = static_cast<int>(b);
      next.nodes = {node, child};
      branches[b].children.push_back(static_cast<int>(branches.size()));
      branches.push_back(next);
    }
  }
  return branches;
}

// Folds each short branch between two junctions into its parent: its children start where it started.
int MergeShortInternalBranches(const Lumen& lumen, std::vector<NodeBranch>* branches, double min_radii) {
  int merged = 0;
  for (size_t b = 1; b < branches->size(); ++b) {
    NodeBranch& branch = (*branches)[b];
    if (branch.children.empty() || branch.parent < 0 ||
        PathLength(lumen, branch.nodes) >= min_radii * MedianRadius(lumen, branch.nodes))
      continue;
    NodeBranch& parent = (*branches)[branch.parent];
    parent.children.erase(std::find(parent.children.begin(), parent.children.end(), int(b)));
    for (int child : branch.children) {
      NodeBranch& c = (*branches)[child];
      c.nodes.insert(c.nodes.begin(), branch.nodes.begin(), branch.nodes.end() - 1);
      c.parent = branch.parent;
      parent.children.push_back(child);
    }
    branch.children.clear();
    branch.parent = -2;  // gone
    ++merged;
  }
  return merged;
}

// Drops leaves shorter (their caps trimmed) than `min_radii` of their own radius: the corners of a wide, short
// branch's end, which the skeleton reaches by two paths. A branch left with one child continues into it.
// Parents come before their children in `branches`, so one pass sees every leaf as the pass leaves it.
int PruneStubs(const Lumen& lumen, std::vector<NodeBranch>* branches, double min_radii) {
  const auto is_stub = [&](const NodeBranch& b) {
    return b.parent >= 0 && b.children.empty() && PathLength(lumen, b.nodes) < min_radii * MedianRadius(lumen, b.nodes);
  };
  int pruned = 0;
  for (NodeBranch& parent : *branches) {
    if (parent.parent == -2 || parent.children.empty()) continue;
    std::vector<int> kept;
    int longest_stub = -1;
    for (int child : parent.children) {
      if (!is_stub((*branches)[child])) {
        kept.push_back(child);
      } else if (longest_stub < 0 ||
                 PathLength(lumen, (*branches)[child].nodes) > PathLength(lumen, (*branches)[longest_stub].nodes)) {
        longest_stub = child;
      }
    }
    // Where every child is a stub, the longest is the rest of the branch, up to its end.
    if (kept.empty()) kept.push_back(longest_stub);
    for (int child : parent.children)
      if (std::find(kept.begin(), kept.end(), child) == kept.end()) {
        (*branches)[child].parent = -2;
        ++pruned;
      }
    parent.children = kept;
  }
  for (NodeBranch& branch : *branches)
    while (branch.parent != -2 && branch.children.size() == 1) {
      NodeBranch& only = (*branches)[branch.children[0]];
      branch.nodes.insert(branch.nodes.end(), only.nodes.begin() + 1, only.nodes.end());
      branch.children = only.children;
      for (int child : branch.children) (*branches)[child].parent = int(&branch - branches->data());
      only.parent = -2;
      only.children.clear();
    }
  return pruned;
}

// Smoothed (a moving average over about 2 mm, the ends fixed so that children start where their parent ends) and
// resampled at most `spacing_mm` apart.
std::vector<CenterlinePoint> Polyline(const Lumen& lumen, const std::vector<int>& nodes, double spacing_mm) {
  const int n = static_cast<int>(nodes.size());
  const int half_window = std::max(1, int(std::lround(1.0 / lumen.VoxelMm())));
  std::vector<CenterlinePoint> smooth(n);
  for (int i = 0; i < n; ++i) {
    const int w = std::min({half_window, i, n - 1 - i});
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int j = i - w; j <= i + w; ++j) sum += lumen.Position(nodes[j]);
    smooth[i].position_mm = sum / (2 * w + 1);
    smooth[i].radius_mm = std::max(lumen.ClearanceAt(smooth[i].position_mm), 0.5 * lumen.VoxelMm());
  }
  std::vector<double> arc(n, 0);
  for (int i = 1; i < n; ++i) arc[i] = arc[i - 1] + (smooth[i].position_mm - smooth[i - 1].position_mm).norm();
  const int segments = std::max(1, int(std::ceil(arc.back() / spacing_mm)));
  std::vector<CenterlinePoint> points;
  for (int k = 0, i = 0; k <= segments; ++k) {
    const double s = arc.back() * k / segments;
    while (i + 2 < n && arc[i + 1] < s) ++i;
    const double span = arc[i + 1] - arc[i];
    const double t = span > 0 ? std::clamp((s - arc[i]) / span, 0.0, 1.0) : 0.0;
    points.push_back({(1 - t) * smooth[i].position_mm + t * smooth[i + 1].position_mm,
                      (1 - t) * smooth[i].radius_mm + t * smooth[i + 1].radius_mm});
  }
  return points;
}

}  // namespace

void CenterlineExtractionOptions::Check(const std::string& context) const {
  CheckOption(voxel_mm >= 0.1 && voxel_mm <= 2, context, "voxel_mm", "must be in [0.1, 2]", voxel_mm);
  CheckOption(min_branch_length_radii >= 0, context, "min_branch_length_radii", "must be >= 0", min_branch_length_radii);
  CheckOption(cover_radii >= 1, context, "cover_radii", "must be >= 1", cover_radii);
  CheckOption(min_internal_branch_radii >= 0, context, "min_internal_branch_radii", "must be >= 0",
              min_internal_branch_radii);
  CheckOption(min_leaf_length_radii >= 0, context, "min_leaf_length_radii", "must be >= 0", min_leaf_length_radii);
  CheckOption(point_spacing_mm > 0 && point_spacing_mm <= 1, context, "point_spacing_mm", "must be in (0, 1]",
              point_spacing_mm);
  if (trachea_point_mm && !trachea_point_mm->allFinite())
    throw InvalidOptions(Cat(context, ": trachea_point must be finite"));
}

CenterlineExtractionOptions ReadCenterlineExtractionOptions(const ConfigReader& section) {
  CenterlineExtractionOptions o;
  o.voxel_mm = section.Get<double>("voxel_mm", o.voxel_mm);
  o.min_branch_length_radii = section.Get<double>("min_branch_length_radii", o.min_branch_length_radii);
  o.cover_radii = section.Get<double>("cover_radii", o.cover_radii);
  o.min_internal_branch_radii = section.Get<double>("min_internal_branch_radii", o.min_internal_branch_radii);
  o.min_leaf_length_radii = section.Get<double>("min_leaf_length_radii", o.min_leaf_length_radii);
  o.point_spacing_mm = section.Get<double>("point_spacing_mm", o.point_spacing_mm);
  o.Check(section.source());
  return o;
}

std::string CenterlineExtractionSummary::BriefReport() const {
  return Cat("centerline: grid ", grid_x, "x", grid_y, "x", grid_z, ", ", lumen_voxels, " lumen voxels, ", paths,
             " paths (", spurs, " spurs and ", stubs, " stubs dropped, ", merged_branches, " branches merged), ", branches, " branches in ",
             generations + 1, " generations, trachea ", trachea_length_mm, " mm long, radius ", trachea_radius_mm,
             " mm, lobes [", lobes, "], ", seconds, " s");
}

namespace {
// Where a branch heads as it leaves its parent: towards its axis point three radii on (a long curved branch's chord
// says where it ends up instead).
Eigen::Vector3d InitialDirection(const Branch& b) {
  double arc = 0;
  for (size_t i = 1; i < b.polyline.size(); ++i) {
    arc += (b.polyline[i].position_mm - b.polyline[i - 1].position_mm).norm();
    if (arc >= 3 * b.radius_mm) return (b.polyline[i].position_mm - b.start_mm).normalized();
  }
  return b.Direction();
}
// The polyline's points of its first (or second) half by arc length.
std::vector<CenterlinePoint> HalfOf(const Branch& b, bool first) {
  const std::vector<CenterlinePoint> axis = b.AxisPoints();
  const double half = 0.5 * b.AxisLength();
  std::vector<CenterlinePoint> points;
  double arc = 0;
  for (size_t i = 0; i < axis.size(); ++i) {
    if (i > 0) arc += (axis[i].position_mm - axis[i - 1].position_mm).norm();
    if ((arc <= half) == first || (first && i == 0) || (!first && i + 1 == axis.size())) points.push_back(axis[i]);
  }
  return points;
}

double MedianRadius(const std::vector<CenterlinePoint>& points) {
  std::vector<double> radii;
  for (const CenterlinePoint& p : points) radii.push_back(p.radius_mm);
  return Median(std::move(radii));
}

}  // namespace

void LabelLobes(AirwayTree* tree) {
  for (Branch& b : tree->branches) b.lobe = "";
  tree->branches[0].lobe = "trachea";
  const Eigen::Vector3d down = tree->branches[0].Direction();  // the trachea's chord: it is nearly straight
  // At each named split the child that carries on downwards is also the wider (RMB, BI, RLL, LLL). A bowed bronchus
  // can leave its narrower child (RML) pointing down where it starts, so the two cues vote: the cosine to `down` and
  // the log of the radius over the branch's first half (a bronchus whose one child the segmentation lost runs on
  // into it, narrower, and its median over the whole would speak for the child).
  const auto downward = [&](int branch) {
    const Branch& b = tree->branches[branch];
    return InitialDirection(b).dot(down) + std::log(MedianRadius(HalfOf(b, true)));
  };
  // The same cues of the branch's second half: for lobar bronchi that begin with a stretch of their parent.
  const auto downward_beyond = [&](int branch) {
    const std::vector<CenterlinePoint> distal = HalfOf(tree->branches[branch], false);
    const Eigen::Vector3d chord = distal.back().position_mm - distal.front().position_mm;
    return chord.normalized().dot(down) + std::log(MedianRadius(distal));
  };
  // Names `branch`'s two children: the more downward one first.
  const auto name_children = [&](int branch, const char* along, const char* across) {
    const std::vector<int>& children = tree->branches[branch].children;
    if (children.size() != 2) return std::pair<int, int>(-1, -1);
    int a = children[0], b = children[1];
    if (downward(b) > downward(a)) std::swap(a, b);
    tree->branches[a].lobe = along;
    tree->branches[b].lobe = across;
    return std::pair<int, int>(a, b);
  };
  const auto [right_main, left_main] = name_children(0, "RMB", "LMB");
  if (right_main >= 0) {
    std::vector<int> right = tree->branches[right_main].children;
    if (right.size() == 3) {
      // A bronchus intermedius shorter than the skeleton resolves: the three lobar bronchi leave the right main
      // bronchus together, the least downward the upper lobe's; the other two share the intermedius' stretch, and
      // part beyond it.
      std::sort(right.begin(), right.end(), [&](int a, int b) { return downward(a) > downward(b); });
      if (downward_beyond(right[1]) > downward_beyond(right[0])) std::swap(right[0], right[1]);
      tree->branches[right[2]].lobe = "RUL";
      tree->branches[right[0]].lobe = "RLL";
      tree->branches[right[1]].lobe = "RML";
    } else {
      const int intermedius = name_children(right_main, "BI", "RUL").first;
      if (intermedius >= 0) name_children(intermedius, "RLL", "RML");
    }
    name_children(left_main, "LLL", "LUL");
  }
  // Ids put parents first, so one pass hands a lobe down the tree.
  for (Branch& b : tree->branches) {
    const std::string& above = b.parent >= 0 ? tree->branches[b.parent].lobe : "";
    if (b.lobe.empty() && (above == "RUL" || above == "RML" || above == "RLL" || above == "LUL" || above == "LLL"))
      b.lobe = above;
  }
}

AirwayTree ExtractCenterline(const TriangleMesh& surface, const CenterlineExtractionOptions& options,
                             const std::string& source, CenterlineExtractionSummary* summary) {
  options.Check();
  const auto start_time = std::chrono::steady_clock::now();
  VoxelGrid<uint8_t> inside;
  try {
    inside = VoxelizeInside(surface, options.voxel_mm, 2 * options.voxel_mm);
  } catch (const Error& error) {
    throw Error(Cat(source, ": ", error.what(), " (centerline.voxel_mm)"));
  }
  KeepLargestLumen(&inside);
  const VoxelGrid<float> distance = DistanceToOutside(inside);
  const Lumen lumen(inside, distance);
  if (lumen.Nodes() == 0)
    throw Error(Cat(source, ": the surface encloses no lumen (not one voxel of ", options.voxel_mm, " mm)"));

  int start = 0;
  if (options.trachea_point_mm) {
    double nearest = std::numeric_limits<double>::infinity();
    lumen.ForBall(*options.trachea_point_mm, 5.0, [&](int node) {
      const double d = (lumen.Position(node) - *options.trachea_point_mm).norm();
      if (d < nearest) nearest = d, start = node;
    });
    if (!std::isfinite(nearest))
      throw Error(Cat(source, ": the trachea point (", options.trachea_point_mm->transpose(),
                      ") is not within 5 mm of the lumen"));
  } else {
    for (int node = 1; node < lumen.Nodes(); ++node)
      if (lumen.Clearance(node) > lumen.Clearance(start)) start = node;
  }
  const int root = FindTracheaEnd(lumen, start, options);
  const Skeleton skeleton = GrowSkeleton(lumen, root, /*root_is_an_end=*/true, options);
  std::vector<NodeBranch> nodes = SplitAtJunctions(lumen, skeleton, root);
  if (nodes[0].nodes.size() < 2)
    throw Error(Cat(source, ": no airway-like tube in the surface: its lumen (", lumen.Nodes(), " voxels of ",
                    options.voxel_mm, " mm) has no axis"));
  const int merged = MergeShortInternalBranches(lumen, &nodes, options.min_internal_branch_radii);

  // Every leaf's tail loses its cap (the root lies past the trachea's); then ids in breadth-first order, parents
  // first.
  for (NodeBranch& b : nodes)
    if (b.parent != -2 && b.children.empty() && b.nodes.size() > 3) {
      std::vector<int> reversed(b.nodes.rbegin(), b.nodes.rend());
      b.nodes.resize(b.nodes.size() - CapLength(lumen, reversed));
    }
  const int stubs = PruneStubs(lumen, &nodes, options.min_leaf_length_radii);
  AirwayTree tree;
  std::vector<int> queue = {0}, id_of(nodes.size(), -1);
  for (size_t q = 0; q < queue.size(); ++q) {
    const NodeBranch& raw = nodes[queue[q]];
    Branch b;
    b.id = static_cast<int>(q);
    id_of[queue[q]] = b.id;
    b.parent = raw.parent < 0 ? -1 : id_of[raw.parent];
    b.polyline = Polyline(lumen, raw.nodes, options.point_spacing_mm);
    b.start_mm = b.polyline.front().position_mm;
    b.end_mm = b.polyline.back().position_mm;
    b.radius_mm = MiddleMedian(b.polyline.size(), [&](size_t i) { return b.polyline[i].radius_mm; });
    b.generation = b.parent < 0 ? 0 : tree.branches[b.parent].generation + 1;
    if (b.parent >= 0) tree.branches[b.parent].children.push_back(b.id);
    tree.branches.push_back(b);
    for (int child : raw.children) queue.push_back(child);
  }
  const Branch& trachea = tree.branches[0];
  const double trachea_length = trachea.AxisLength();
  if (!(trachea.radius_mm >= 2 && trachea.radius_mm <= 25 && trachea_length >= 3 * trachea.radius_mm))
    throw Error(Cat(source, ": no airway-like tube in the surface: its widest tube is ", 2 * trachea.radius_mm,
                    " mm across and ", trachea_length, " mm long (a trachea is 4-50 mm across and 3 radii long)"));
  tree.Check(source);
  LabelLobes(&tree);
  if (summary) {
    summary->grid_x = inside.nx, summary->grid_y = inside.ny, summary->grid_z = inside.nz;
    summary->lumen_voxels = lumen.Nodes();
    summary->paths = static_cast<int>(skeleton.ends.size());
    summary->spurs = skeleton.spurs;
    summary->merged_branches = merged;
    summary->stubs = stubs;
    summary->branches = static_cast<int>(tree.branches.size());
    summary->generations = tree.MaxGeneration();
    summary->trachea_radius_mm = trachea.radius_mm;
    summary->trachea_length_mm = trachea_length;
    summary->lobes.clear();
    for (const char* lobe : {"RMB", "LMB", "RUL", "BI", "RML", "RLL", "LUL", "LLL"})
      for (const Branch& b : tree.branches)
        if (b.lobe == lobe && (b.parent < 0 || tree.branches[b.parent].lobe != lobe))
          summary->lobes += summary->lobes.empty() ? lobe : Cat(" ", lobe);
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  }
  return tree;
}

}  // namespace ddvnb
