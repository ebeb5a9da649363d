#pragma once
// The centreline of an airway surface that came without one (a CT segmentation): the lumen voxelised, its
// distance to the wall at every voxel, and a TEASAR-style skeleton (Sato et al. 2000): from the trachea's end,
// repeatedly the farthest voxel not yet explained is joined to the skeleton by the path that keeps to the lumen's
// middle, and the tube around the path counts as explained. Paths too short for their lumen are bumps of the wall,
// not branches. The paths split into branches at their junctions: curved polylines with their radii, generations
// from the trachea, and lobes labelled where the tree has the normal shape.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "sim/airway_tree.h"
#include "sim/triangle_mesh.h"

namespace ddvnb {

class ConfigReader;

struct CenterlineExtractionOptions {
  double voxel_mm = 0.5;
  // A point in the trachea, for a surface whose trachea the extraction would not find (else: the end of the
  // widest tube, the one reached from the widest voxel without passing through a narrower lumen).
  std::optional<Eigen::Vector3d> trachea_point_mm;
  // A path is a spur (a bump of the wall, a wide cap's corner) unless it reaches this many of its own radii (past
  // its rounded end) beyond the lumen it joins (its length less the clearance at the junction).
  double min_branch_length_radii = 1.5;
  // Voxels within this many radii of a skeleton path (plus one voxel) are explained by it.
  double cover_radii = 1.5;
  // A branch between two junctions shorter than this many radii is merged into its parent (one bifurcation
  // seen as two).
  double min_internal_branch_radii = 1.0;
  // A leaf shorter than this many of its radii (its rounded end trimmed) is a stub, a corner of a wide end.
  double min_leaf_length_radii = 1.25;
  double point_spacing_mm = 1.0;  // the polylines' sampling, at most
  void Check(const std::string& context = "centerline") const;
};

CenterlineExtractionOptions ReadCenterlineExtractionOptions(const ConfigReader& section);

struct CenterlineExtractionSummary {
  int grid_x = 0, grid_y = 0, grid_z = 0;
  int64_t lumen_voxels = 0;
  int paths = 0, spurs = 0, stubs = 0, merged_branches = 0;
  int branches = 0, generations = 0;
  double trachea_radius_mm = 0, trachea_length_mm = 0;
  std::string lobes;  // "RMB LMB RUL BI RML RLL LUL LLL" as far as labelled
  double seconds = 0;
  std::string BriefReport() const;
};

// `surface` must bound a volume (RepairMesh caps open ends). Throws Error naming `source` when the surface holds
// no airway-like tube (no lumen, or a widest tube that is not tube-shaped or not of a trachea's size).
AirwayTree ExtractCenterline(const TriangleMesh& surface, const CenterlineExtractionOptions& options,
                             const std::string& source, CenterlineExtractionSummary* summary = nullptr);

// Lobes by the anatomy's asymmetry, in any frame: of the trachea's two children the right main bronchus is the one
// that leaves nearer the trachea's direction and is the wider, and so are the bronchus intermedius (against the right
// upper lobe's), the right lower lobe's (against the middle lobe's) and the left lower lobe's (against the left
// upper lobe's); the two cues are summed (cosine to the trachea's direction + log of the radius over the branch's
// first half). A right main bronchus with three children (an intermedius too short to resolve) gives the upper lobe
// to the least downward; the other two are told apart beyond the stretch they share. Branches below a lobar bronchus
// take its lobe; where a branch has other children than these, its subtree stays "".
void LabelLobes(AirwayTree* tree);

}  // namespace ddvnb
