#pragma once
// Small meshes with closed-form geometry for the simulator's tests.
#include "sim/triangle_mesh.h"

namespace ddvnb::testing {

// An open tube of radius r around the z axis from z0 to z1: `sides`-gon cross-section, `rings` + 1 vertex rings.
inline TriangleMesh Tube(double radius, double z0, double z1, int sides = 64, int rings = 8) {
  TriangleMesh mesh;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < sides; ++i) {
      const double a = 2 * M_PI * i / sides;
      mesh.vertices.emplace_back(float(radius * std::cos(a)), float(radius * std::sin(a)),
                                 float(z0 + (z1 - z0) * j / rings));
    }
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < sides; ++i) {
      const int a = j * sides + i, b = j * sides + (i + 1) % sides, c = a + sides, d = b + sides;
      mesh.faces.emplace_back(a, b, d);
      mesh.faces.emplace_back(a, d, c);
    }
  return mesh;
}

// A closed tetrahedron, consistently oriented.
inline TriangleMesh Tetrahedron() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

}  // namespace ddvnb::testing
