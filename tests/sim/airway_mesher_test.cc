#include "sim/airway_mesher.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "sim/airway_generator.h"
#include "sim/mesh_io.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

AirwayTree SmallTree(uint64_t seed) {
  AirwayGeneratorOptions options;
  options.max_generation = 4;
  return GenerateAirwayTree(options, seed);
}

// One straight branch of radius 6 mm from the origin down to z = -40 mm.
AirwayTree LoneTrachea() {
  AirwayTree tree;
  Branch b;
  b.start_mm = Eigen::Vector3d(0, 0, 0);
  b.end_mm = Eigen::Vector3d(0, 0, -40);
  b.radius_mm = 6;
  b.lobe = "trachea";
  tree.branches.push_back(b);
  return tree;
}

TEST(AirwayMesher, GeneratedAirwayIsWatertightAndManifold) {
  AirwayMesherOptions options;
  options.voxel_mm = 1.0;
  for (uint64_t seed : {1, 2}) {
    const TriangleMesh mesh = MeshAirway(SmallTree(seed), options);
    const MeshTopology topology = AnalyzeTopology(mesh);
    EXPECT_TRUE(topology.Manifold()) << topology.BriefReport();
    EXPECT_EQ(topology.misoriented_edges, 0) << topology.BriefReport();
    EXPECT_EQ(topology.euler_characteristic, 2) << "one closed lumen without handles: " << topology.BriefReport();
  }
}

// Welded (vertices at one position merged, as a CT pipeline or ddvnb-sim's own LoadMesh does), a generated airway
// is still a closed 2-manifold: every edge in exactly two faces that use it in opposite directions. Coincident
// sheets (a simplifier's fin, two end-cap fans on one centre) show only once their vertices are merged.
TEST(AirwayMesher, WeldedGeneratedAirwaysHaveEveryEdgeInTwoOppositeFaces) {
  AirwayMesherOptions options;
  options.voxel_mm = 1.0;
  for (uint64_t seed : {11, 12, 13, 14, 15, 16}) {
    TriangleMesh mesh = MeshAirway(SmallTree(seed), options);
    WeldVertices(&mesh);
    const MeshTopology topology = AnalyzeTopology(mesh);
    EXPECT_EQ(topology.boundary_edges + topology.non_manifold_edges + topology.misoriented_edges, 0)
        << "seed " << seed << ": " << topology.BriefReport();
    EXPECT_TRUE(topology.Manifold()) << "seed " << seed << ": " << topology.BriefReport();
  }
}

TEST(AirwayMesher, SingleBranchSurfaceLiesAtItsRadius) {
  // A lone straight branch meshes to a capsule: every vertex at distance R from the axis segment (within the
  // linear interpolation error of the field, far below a voxel).
  const AirwayTree tree = LoneTrachea();
  const Branch& b = tree.branches[0];
  AirwayMesherOptions options;
  options.voxel_mm = 0.5;
  options.simplify_error_mm = 0;  // the marched surface itself (mesh_simplifier_test bounds the simplification)
  const TriangleMesh mesh = MeshAirway(tree, options);
  double worst = 0;
  for (const Eigen::Vector3f& v : mesh.vertices)
    worst = std::max(worst, std::abs(DistanceToSegment(v.cast<double>(), b.start_mm, b.end_mm) - b.radius_mm));
  EXPECT_LT(worst, 0.05 * options.voxel_mm);
  EXPECT_EQ(AnalyzeTopology(mesh).euler_characteristic, 2);
}

TEST(AirwayMesher, FlattenedTracheaHasAFlatPosteriorWall) {
  // A trachea of radius 6 flattened by 0.25: a capsule cut by the plane y = 4.5 (posterior = +y). Every vertex
  // lies on the capsule in front of the plane or on the plane inside the capsule.
  const AirwayTree tree = LoneTrachea();
  const Branch& b = tree.branches[0];
  AirwayMesherOptions options;
  options.voxel_mm = 0.5;
  options.simplify_error_mm = 0;
  options.trachea_flattening = 0.25;
  const TriangleMesh mesh = MeshAirway(tree, options);
  int on_wall = 0;
  double worst = 0, deepest = -1e9, front = 1e9;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const double to_capsule = DistanceToSegment(v.cast<double>(), b.start_mm, b.end_mm) - b.radius_mm;
    const double to_wall = v.y() - 4.5;
    worst = std::max(worst, std::min(std::abs(to_capsule), std::abs(to_wall)));
    deepest = std::max(deepest, double(v.y()));
    front = std::min(front, double(v.y()));
    if (std::abs(to_wall) < 0.01 && to_capsule < -1) ++on_wall;
  }
  EXPECT_LT(worst, 0.25 * options.voxel_mm);
  EXPECT_NEAR(deepest, 4.5, 0.05);
  EXPECT_NEAR(front, -6.0, 0.05);
  EXPECT_GT(on_wall, 100);
  EXPECT_EQ(AnalyzeTopology(mesh).euler_characteristic, 2);
  options.trachea_flattening = 0.6;
  EXPECT_ERROR_MENTIONS(MeshAirway(tree, options), "trachea_flattening");
}

TEST(AirwayMesher, BifurcationsAreSmoothNotSlit) {
  // Every surface vertex lies on the capsule union's wall, pulled inwards at most by the smooth union's k/4
  // (plus the linear interpolation error of the field: ~h^2 / 8r on thin branches, up to ~h/2 across the creases
  // where two capsules meet): an internal face left inside the lumen (a parent's cap inside its daughters,
  // a slit) would sit millimetres deep.
  const AirwayTree tree = SmallTree(3);
  AirwayMesherOptions options;
  options.voxel_mm = 0.75;
  const TriangleMesh mesh = MeshAirway(tree, options);
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const double distance = tree.SignedDistance(v.cast<double>());
    ASSERT_GT(distance, -options.blend_mm / 4 - 0.6 * options.voxel_mm);
    ASSERT_LT(distance, 0.6 * options.voxel_mm);
  }
}

// Curved, tapered bronchi: the surface lies on the tubes of their polylines' radii (the smooth union at
// bifurcations moves it by up to a quarter of blend_mm), watertight.
TEST(AirwayMesher, CurvedTaperedBranchesSurfaceLiesOnTheirPolylinesTubes) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 4;
  generator.curvature = 0.1;
  generator.taper = 0.4;
  const AirwayTree tree = GenerateAirwayTree(generator, 5);
  AirwayMesherOptions options;
  options.voxel_mm = 0.5;
  const TriangleMesh mesh = MeshAirway(tree, options);
  EXPECT_TRUE(AnalyzeTopology(mesh).Manifold());
  std::vector<double> off;
  for (const Eigen::Vector3f& v : mesh.vertices) off.push_back(std::abs(tree.SignedDistance(v.cast<double>())));
  std::sort(off.begin(), off.end());
  EXPECT_LT(off[off.size() / 2], 0.05);
  EXPECT_LT(off[off.size() * 95 / 100], 0.3);
  // The chords' tubes are not the surface: a bowed branch's middle lies off its chord.
  AirwayTree straight = tree;
  for (Branch& b : straight.branches) b.polyline.clear();
  std::vector<double> chord_off;
  for (const Eigen::Vector3f& v : mesh.vertices) chord_off.push_back(std::abs(straight.SignedDistance(v.cast<double>())));
  std::sort(chord_off.begin(), chord_off.end());
  EXPECT_GT(chord_off[chord_off.size() * 95 / 100], 0.6);
}

TEST(AirwayMesher, Deterministic) {
  AirwayMesherOptions options;
  options.voxel_mm = 1.5;
  const TriangleMesh a = MeshAirway(SmallTree(9), options), b = MeshAirway(SmallTree(9), options);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  EXPECT_TRUE(std::equal(a.vertices.begin(), a.vertices.end(), b.vertices.begin()));
  EXPECT_TRUE(std::equal(a.faces.begin(), a.faces.end(), b.faces.begin()));
}

}  // namespace
}  // namespace ddvnb
