#pragma once
// The airway as a branch graph: each branch a straight segment from its parent's end (or the trachea's
// entry) to its own end, with a lumen radius. It is what the generator grows, what a branch table describes,
// what the mesher turns into a surface and what paths follow. Written as centerline.yaml.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/trajectory_io.h"

namespace ddvnb {

// A point of a curved branch's axis and the lumen's radius there.
struct CenterlinePoint {
  Eigen::Vector3d position_mm;
  double radius_mm = 0;
};

struct Branch {
  int id = 0;
  int parent = -1;                    // -1 for the trachea
  std::vector<int> children;
  Eigen::Vector3d start_mm, end_mm;   // world frame
  double radius_mm = 0;
  int generation = 0;                 // trachea 0, main bronchi 1, ...
  std::string lobe;                   // "trachea", "RMB", "LMB", "RUL", "BI", ... or "" where unknown
  // A curved branch's axis from start_mm to end_mm (a point every <= 1 mm, as extracted from a surface);
  // empty for a straight one. radius_mm is then the typical radius along it.
  std::vector<CenterlinePoint> polyline;

  double Length() const { return (end_mm - start_mm).norm(); }
  Eigen::Vector3d Direction() const { return (end_mm - start_mm).normalized(); }
  // Along the axis: the polyline where there is one, else the straight segment.
  double AxisLength() const;
  // The axis as points: the polyline, or a straight branch's two ends (each with the branch's radius).
  std::vector<CenterlinePoint> AxisPoints() const;
  // The axis' point nearest to `point_mm`: its arc length from the start, its distance and the lumen's radius
  // there (interpolated along a polyline).
  struct AxisProjection {
    double arc_mm = 0, distance_mm = 0, radius_mm = 0;
    Eigen::Vector3d axis_point_mm = Eigen::Vector3d::Zero();
  };
  AxisProjection Project(const Eigen::Vector3d& point_mm) const;
  // The axis' point at `arc_mm` from the start (clamped to the axis), and its direction there.
  Eigen::Vector3d AxisPoint(double arc_mm) const;
  Eigen::Vector3d AxisDirection(double arc_mm) const;
};

struct AirwayTree {
  std::vector<Branch> branches;  // branches[i].id == i; branches[0] is the trachea

  // Throws Error("<source>: ...") unless ids are 0..n-1, branch 0 is the only root, parents and children agree,
  // and every radius and length is positive and finite.
  void Check(const std::string& source) const;
  std::vector<int> Leaves() const;
  // Branch ids from the trachea down to `branch_id`.
  std::vector<int> RouteTo(int branch_id) const;
  int MaxGeneration() const;

  // Signed distance (mm) to the lumen wall of the union of the branches as capsules (as tubes along a curved
  // branch's polyline, of its radii): negative inside.
  double SignedDistance(const Eigen::Vector3d& point_mm) const;
  // The branch whose wall is nearest to the point from inside (where it lies inside one; otherwise the nearest).
  int BranchAt(const Eigen::Vector3d& point_mm) const;
  // `point_mm` where it lies `margin_mm` or more inside the lumen; else the nearest point that does of the branch
  // whose wall is nearest (on its axis where the branch is narrower than twice the margin).
  Eigen::Vector3d KeepInside(const Eigen::Vector3d& point_mm, double margin_mm) const;
};

// Towards the patient's back, from the anatomy alone, in any right-handed frame (LPS, RAS): superior (against the
// trachea's direction) x left (along the left main bronchus, lobe "LMB"). None where no child of the trachea is
// labelled LMB.
std::optional<Eigen::Vector3d> PosteriorDirection(const AirwayTree& tree);
// The patient's back as one of the frame's axes: a CT's frame is the patient's axes (LPS, RAS; the generator's is
// LPS), and the anatomy (PosteriorDirection) says which of them points to the back, and which way. +y (LPS) where
// the tree's left main bronchus is not labelled. What the simulator draws there: the trachea's ringless,
// flattened back wall and the scope's first roll.
Eigen::Vector3d PosteriorAxis(const AirwayTree& tree);

// Generations as the tables group them: the trachea (0), 1-2, 3-4 and 5+ (the periphery, where targets lie).
const std::vector<std::string>& GenerationGroupNames();
// Per pose, its group (an index into GenerationGroupNames) by the branch it is in.
std::vector<int> GenerationGroups(const AirwayTree& tree, const Trajectory& poses);

// centerline.yaml: `branches:` list of {id, parent, children, start, end, radius, generation, lobe} and, for a
// curved branch, `polyline: [[x, y, z, radius], ...]`.
void SaveCenterline(const AirwayTree& tree, const std::string& path);
AirwayTree LoadCenterline(const std::string& path);
// centerline.csv: `branch,parent,generation,lobe,x,y,z,radius`, one row per centreline point (a straight branch
// sampled every <= 1 mm), written atomically.
void SaveCenterlineCsv(const AirwayTree& tree, const std::string& path);

// Distance from `point` to the segment [a, b], and the segment's point nearest to it.
double DistanceToSegment(const Eigen::Vector3d& point, const Eigen::Vector3d& a, const Eigen::Vector3d& b);
Eigen::Vector3d NearestOnSegment(const Eigen::Vector3d& point, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace ddvnb
