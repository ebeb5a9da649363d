#pragma once
// Small branch trees with closed-form geometry for the tests of what reads a centreline.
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

}  // namespace ddvnb::testing
