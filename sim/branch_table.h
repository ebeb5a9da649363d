#pragma once
// Airway trees from a branch table, as CT segmentation tools export them: a CSV with a header row; columns
// x1,y1,z1,x2,y2,z2,radius (mm) required, id, parent, generation optional. Row 0 is the trachea. Without a
// parent column, a branch's parent is the one whose end point is its start point.
#include <string>

#include "sim/airway_tree.h"

namespace ddvnb {

// Errors name the file, the line and the column.
AirwayTree LoadBranchTable(const std::string& path);
AirwayTree ParseBranchTable(const std::string& text, const std::string& source);

}  // namespace ddvnb
