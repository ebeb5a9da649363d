#include "sim/mesh_simplifier.h"

#include <gtest/gtest.h>

#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "tests/sim/test_meshes.h"

namespace ddvnb {
namespace {

TEST(MeshSimplifier, KeepsAClosedManifoldWithinTheErrorBound) {
  // A lone capsule meshed finely: after simplification every vertex still lies at the radius within a small
  // multiple of the bound (the bound is an RMS over the merged planes), and the surface stays closed.
  AirwayTree tree;
  Branch b;
  b.start_mm = Eigen::Vector3d(0, 0, 0);
  b.end_mm = Eigen::Vector3d(0, 0, -30);
  b.radius_mm = 5;
  tree.branches.push_back(b);
  AirwayMesherOptions fine;
  fine.voxel_mm = 0.4;
  fine.simplify_error_mm = 0;
  TriangleMesh mesh = MeshAirway(tree, fine);
  const size_t before = mesh.faces.size();
  SimplifyOptions options;
  options.max_error_mm = 0.02;
  const SimplifySummary summary = SimplifyMesh(&mesh, options);
  EXPECT_LT(mesh.faces.size(), before / 3) << summary.BriefReport();
  const MeshTopology topology = AnalyzeTopology(mesh);
  EXPECT_TRUE(topology.Manifold()) << topology.BriefReport();
  EXPECT_EQ(topology.misoriented_edges, 0);
  EXPECT_EQ(topology.euler_characteristic, 2);
  for (const Eigen::Vector3f& v : mesh.vertices)
    EXPECT_NEAR(DistanceToSegment(v.cast<double>(), b.start_mm, b.end_mm), b.radius_mm, 0.1);
}

TEST(MeshSimplifier, GeneratedAirwayStaysManifold) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 4;
  AirwayMesherOptions mesher;
  mesher.voxel_mm = 0.8;
  mesher.simplify_error_mm = 0.05;
  const TriangleMesh mesh = MeshAirway(GenerateAirwayTree(generator, 8), mesher);
  const MeshTopology topology = AnalyzeTopology(mesh);
  EXPECT_TRUE(topology.Manifold()) << topology.BriefReport();
  EXPECT_EQ(topology.misoriented_edges, 0) << topology.BriefReport();
  EXPECT_EQ(topology.euler_characteristic, 2);
}

TEST(MeshSimplifier, ZeroErrorChangesNothingOnATetrahedron) {
  TriangleMesh mesh = testing::Tetrahedron();
  SimplifyOptions options;
  options.max_error_mm = 0;
  SimplifyMesh(&mesh, options);
  EXPECT_EQ(mesh.faces.size(), 4u);
}

}  // namespace
}  // namespace ddvnb
