#include "sim/mesh_io.h"

#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "core/atomic_file.h"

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
  std::ofstream(dir.Path("tet.off")) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("tet.off")), "tet.off", "STL, OBJ or PLY");
}

// A header that declares 50 M vertices and 100 M faces over ten lines of data hung render inside assimp's reader.
TEST(MeshIo, APlyHeaderThatDeclaresMoreThanTheFileHoldsIsRefusedAtOnce) {
  testing::TempDir dir;
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 50000000\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 100000000\nproperty list uchar int vertex_indices\n"
                             "end_header\n";
  std::string data;
  for (int i = 0; i < 10; ++i) data += "0 0 0\n";
  std::ofstream(dir.Path("lies.ply")) << header << data;
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("lies.ply")), "lies.ply", "50000000 vertex, 100000000 face",
                        "too little data");
  // Binary: 12 bytes a vertex, at least 1 a face.
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_ERROR_MENTIONS(CheckPlyHeader(binary + std::string(4 * 12 + 3, '\0'), "short.ply"), "short.ply",
                        "bytes: 51 of at least 52");
  EXPECT_NO_THROW(CheckPlyHeader(binary + std::string(4 * 12 + 4, '\0'), "enough.ply"));
  EXPECT_ERROR_MENTIONS(CheckPlyHeader("ply\nformat ascii 1.0\nelement vertex lots\nend_header\n", "count.ply"),
                        "count.ply", "no count");
  EXPECT_ERROR_MENTIONS(CheckPlyHeader("ply\nformat ascii 1.0\nelement vertex 3\n", "open.ply"), "open.ply",
                        "no end_header");
  // A binary STL that declares a million triangles in 134 bytes.
  std::string stl(84 + 50, '\0');
  const uint32_t declared = 1000000;
  std::memcpy(&stl[80], &declared, 4);
  EXPECT_ERROR_MENTIONS(CheckStlHeader(stl, "lies.stl"), "lies.stl", "declares 1000000 triangles", "has 134");
  const uint32_t one = 1;
  std::memcpy(&stl[80], &one, 4);
  EXPECT_NO_THROW(CheckStlHeader(stl, "one.stl"));
  EXPECT_NO_THROW(CheckStlHeader("solid x\nendsolid x\n", "ascii.stl"));
  // The project's own PLY passes.
  SavePly(testing::Tube(3.25, -1, 7.5, 12, 3), dir.Path("tube.ply"));
  EXPECT_NO_THROW(CheckPlyHeader(ReadFile(dir.Path("tube.ply")), "tube.ply"));
}

}  // namespace
}  // namespace ddvnb
