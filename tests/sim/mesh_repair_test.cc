#include "sim/mesh_repair.h"

#include <gtest/gtest.h>

#include "tests/sim/test_meshes.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// A closed cube of side `side` from the origin, 12 faces facing outwards.
TriangleMesh Cube(float side, const Eigen::Vector3f& offset = Eigen::Vector3f::Zero()) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) mesh.vertices.push_back(offset + side * Eigen::Vector3f(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  mesh.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

// Every face with its own three vertices, as STL stores a surface, each copy a little off.
TriangleMesh Soup(const TriangleMesh& mesh, float jitter) {
  TriangleMesh soup;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const int first = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k)
      soup.vertices.push_back(mesh.vertices[f[k]] + Eigen::Vector3f::Constant(jitter * ((first + k) % 3 - 1)));
    soup.faces.emplace_back(first, first + 1, first + 2);
  }
  return soup;
}

TEST(MeshRepair, TheCubeOfAnExportIsOneClosedOutwardSurfaceAgain) {
  ASSERT_NEAR(SignedVolume(Cube(10)), 1000, 1e-3);  // the fixture faces outwards
  TriangleMesh mesh = Soup(Cube(10), 2e-6f);
  mesh.faces.push_back(mesh.faces[3]);                          // a repeat
  mesh.faces.emplace_back(mesh.faces[5][2], mesh.faces[5][1], mesh.faces[5][0]);  // a repeat turned over
  mesh.faces.emplace_back(0, 0, 1);                             // a repeated index
  const int line = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), {{20, 0, 0}, {21, 0, 0}, {22, 0, 0}});
  mesh.faces.emplace_back(line, line + 1, line + 2);            // no area
  for (int i = 0; i < 12; i += 3) std::swap(mesh.faces[i][1], mesh.faces[i][2]);  // some faces turned inwards
  const TriangleMesh island = testing::Tetrahedron();
  const int base = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3f& v : island.vertices) mesh.vertices.push_back(v + Eigen::Vector3f(50, 50, 50));
  for (const Eigen::Vector3i& f : island.faces) mesh.faces.push_back(f + Eigen::Vector3i::Constant(base));

  const MeshRepairSummary summary = RepairMesh(&mesh, MeshRepairOptions(), "cube.stl");
  EXPECT_EQ(summary.dropped_components, 1);
  EXPECT_EQ(summary.dropped_component_faces, 4);
  EXPECT_EQ(summary.duplicate_faces, 2);
  EXPECT_EQ(summary.degenerate_faces, 2);
  EXPECT_EQ(summary.welded_vertices, 36 - 8);
  EXPECT_EQ(summary.holes_capped, 0);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.faces.size(), 12u);
  EXPECT_TRUE(summary.topology.Manifold()) << summary.BriefReport();
  EXPECT_EQ(summary.topology.misoriented_edges, 0);
  EXPECT_NEAR(SignedVolume(mesh), 1000, 0.1);
}

TEST(MeshRepair, AnInsideOutSurfaceIsTurnedToFaceOutwards) {
  TriangleMesh mesh = Cube(10);
  for (Eigen::Vector3i& f : mesh.faces) std::swap(f[1], f[2]);
  const MeshRepairSummary summary = RepairMesh(&mesh, MeshRepairOptions(), "cube.ply");
  EXPECT_EQ(summary.flipped_faces, 12);
  EXPECT_NEAR(SignedVolume(mesh), 1000, 1e-3);
}

TEST(MeshRepair, OpenEndsAreCappedAndTheWidestIsTheTubesDiameter) {
  TriangleMesh mesh = testing::Tube(6, 0, 40, 48, 4);
  const MeshRepairSummary summary = RepairMesh(&mesh, MeshRepairOptions(), "tube.stl");
  EXPECT_EQ(summary.holes_capped, 2);
  EXPECT_NEAR(summary.largest_hole_mm, 12, 1e-3);
  EXPECT_TRUE(summary.topology.Manifold()) << summary.BriefReport();
  EXPECT_EQ(summary.topology.misoriented_edges, 0);
  // The capped 48-gon prism: its area (48/2 r^2 sin(2 pi/48)) times its length, facing outwards.
  EXPECT_NEAR(SignedVolume(mesh), 24 * 36 * std::sin(2 * M_PI / 48) * 40, 1e-2);
}

TEST(MeshRepair, NothingButDegenerateFacesAndManyNonManifoldEdgesAreErrors) {
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.faces = {{0, 1, 2}};
  EXPECT_ERROR_MENTIONS(RepairMesh(&flat, MeshRepairOptions(), "flat.stl"), "flat.stl", "degenerate");
  // Fins: every edge of a strip shared by three faces.
  TriangleMesh book;
  for (int i = 0; i < 20; ++i) {
    const int b = static_cast<int>(book.vertices.size());
    book.vertices.insert(book.vertices.end(), {{float(i), 0, 0}, {float(i), 1, 0}, {float(i) + 0.5f, 0.5f, 1},
                                               {float(i) + 0.5f, 0.5f, -1}, {float(i) + 0.5f, 2, 0}});
    book.faces.insert(book.faces.end(), {{b, b + 1, b + 2}, {b, b + 1, b + 3}, {b, b + 1, b + 4}});
  }
  EXPECT_ERROR_MENTIONS(RepairMesh(&book, MeshRepairOptions(), "book.obj"), "book.obj", "non-manifold beyond repair");
}

}  // namespace
}  // namespace ddvnb
