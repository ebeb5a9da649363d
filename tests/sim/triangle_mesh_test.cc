#include "sim/triangle_mesh.h"

#include <gtest/gtest.h>

#include "tests/sim/test_meshes.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(TriangleMesh, ClosedTetrahedronIsAWatertightManifoldSphere) {
  const MeshTopology t = AnalyzeTopology(testing::Tetrahedron());
  EXPECT_TRUE(t.Watertight());
  EXPECT_TRUE(t.Manifold());
  EXPECT_EQ(t.misoriented_edges, 0);
  EXPECT_EQ(t.euler_characteristic, 2);  // V - E + F = 4 - 6 + 4
}

TEST(TriangleMesh, OpenTubeHasBoundaryEdges) {
  const MeshTopology t = AnalyzeTopology(testing::Tube(5, 0, 10, 16, 2));
  EXPECT_EQ(t.boundary_edges, 2 * 16);  // the two open rims
  EXPECT_FALSE(t.Watertight());
  EXPECT_EQ(t.euler_characteristic, 0);  // an annulus
}

TEST(TriangleMesh, DetectsNonManifoldAndMisorientedPieces) {
  // Two tetrahedra touching at one vertex: watertight by edges, but the shared vertex has two fans.
  TriangleMesh bowtie = testing::Tetrahedron();
  const int offset = 4;
  for (const Eigen::Vector3f& v : testing::Tetrahedron().vertices) bowtie.vertices.push_back(-v);
  for (const Eigen::Vector3i& f : testing::Tetrahedron().faces) {
    Eigen::Vector3i g = f.array() + offset;
    for (int k = 0; k < 3; ++k)
      if (g[k] == offset) g[k] = 0;  // share vertex 0
    bowtie.faces.push_back(g);
  }
  const MeshTopology t = AnalyzeTopology(bowtie);
  EXPECT_TRUE(t.Watertight());
  EXPECT_EQ(t.non_manifold_vertices, 1);
  EXPECT_FALSE(t.Manifold());

  TriangleMesh flipped = testing::Tetrahedron();
  std::swap(flipped.faces[0][1], flipped.faces[0][2]);
  EXPECT_EQ(AnalyzeTopology(flipped).misoriented_edges, 3);
}

TEST(TriangleMesh, CheckRejectsBadMeshes) {
  TriangleMesh empty;
  empty.vertices = {{0, 0, 0}};
  EXPECT_ERROR_MENTIONS(empty.Check("empty.ply"), "empty.ply", "no faces");
  TriangleMesh nan = testing::Tetrahedron();
  nan.vertices[2].y() = std::nanf("");
  EXPECT_ERROR_MENTIONS(nan.Check("nan.obj"), "nan.obj", "vertex 2", "not finite");
  TriangleMesh out_of_range = testing::Tetrahedron();
  out_of_range.faces[1][2] = 9;
  EXPECT_ERROR_MENTIONS(out_of_range.Check("x.ply"), "face 1", "vertex 9");
}

}  // namespace
}  // namespace ddvnb
