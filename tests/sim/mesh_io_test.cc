#include "sim/mesh_io.h"

#include <fstream>

#include <gtest/gtest.h>

#include "tests/sim/test_meshes.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(MeshIo, PlyRoundTripIsExact) {
  testing::TempDir dir;
  const TriangleMesh mesh = testing::Tube(3.25, -1, 7.5, 12, 3);
  SavePly(mesh, dir.Path("tube.ply"));
  const TriangleMesh back = LoadMesh(dir.Path("tube.ply"));
  ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
  ASSERT_EQ(back.faces.size(), mesh.faces.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) EXPECT_EQ(back.vertices[i], mesh.vertices[i]);
  for (size_t i = 0; i < mesh.faces.size(); ++i) EXPECT_EQ(back.faces[i], mesh.faces[i]);
}

TEST(MeshIo, StlVerticesAreWeldedIntoAClosedSurface) {
  // STL repeats each vertex per face; after welding the tetrahedron is watertight again.
  testing::TempDir dir;
  const TriangleMesh tet = testing::Tetrahedron();
  std::ofstream stl(dir.Path("tet.stl"));
  stl << "solid tet\n";
  for (const Eigen::Vector3i& f : tet.faces) {
    stl << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = tet.vertices[f[k]];
      stl << "vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    stl << "endloop\nendfacet\n";
  }
  stl << "endsolid tet\n";
  stl.close();
  const TriangleMesh mesh = LoadMesh(dir.Path("tet.stl"));
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.faces.size(), 4u);
  EXPECT_TRUE(AnalyzeTopology(mesh).Manifold());
}

TEST(MeshIo, BadMeshesAreClearErrors) {
  testing::TempDir dir;
  std::ofstream(dir.Path("points.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("points.obj")), "points.obj");
  std::ofstream(dir.Path("nan.obj")) << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("nan.obj")), "nan.obj", "not finite");
  std::ofstream(dir.Path("garbage.ply")) << "this is not a mesh\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("garbage.ply")), "garbage.ply");
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("absent.stl")), "absent.stl");
}

}  // namespace
}  // namespace ddvnb
