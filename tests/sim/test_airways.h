#pragma once
// Small branch trees with closed-form geometry for the tests of what reads a centreline.
#include <cmath>

#include <Eigen/Geometry>

#include "sim/airway_tree.h"

namespace ddvnb::testing {

// A trachea along z (radius 8, 100 mm) and one bronchus along x from its end (radius 5, 40 mm, generation 3).
inline AirwayTree TwoTubes() {
  AirwayTree tree;
  Branch trachea;
  trachea.start_mm = {0, 0, 0};
  trachea.end_mm = {0, 0, 100};
  trachea.radius_mm = 8;
  trachea.children = {1};
  Branch bronchus;
  bronchus.id = 1;
  bronchus.parent = 0;
  bronchus.start_mm = {0, 0, 100};
  bronchus.end_mm = {40, 0, 100};
  bronchus.radius_mm = 5;
  bronchus.generation = 3;
  tree.branches = {trachea, bronchus};
  tree.Check("test");
  return tree;
}

// The airway turned 180 deg about z, as a CT in RAS holds what the generator makes in LPS.
inline AirwayTree TurnedToRas(AirwayTree tree) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Branch& b : tree.branches) {
    b.start_mm = turn * b.start_mm, b.end_mm = turn * b.end_mm;
    for (CenterlinePoint& point : b.polyline) point.position_mm = turn * point.position_mm;
  }
  return tree;
}

}  // namespace ddvnb::testing
