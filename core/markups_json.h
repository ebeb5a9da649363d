#pragma once
// Curves as 3D Slicer's Markups JSON (.mrk.json, schema markups-v1.0.3): the centreline and trajectories a Slicer
// user loads beside the airway model. Positions are written as they are, in mm, in the model's frame; the file
// states `coordinate_system`, which is LPS by default because Slicer reads a model file (PLY, STL) without a
// coordinate-system note as LPS, so the curves land on the model as loaded.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ddvnb {

struct MarkupsCurve {
  std::string name;
  std::vector<Eigen::Vector3d> points_mm;
  std::array<double, 3> color = {1.0, 0.5, 0.0};  // RGB in [0, 1]
  std::string description;
};

// The JSON text of one file holding every curve (Slicer loads each as a curve node). Throws on a curve with no
// points, a point that is not finite, or a coordinate system other than LPS and RAS.
std::string MarkupsJson(const std::vector<MarkupsCurve>& curves, const std::string& coordinate_system = "LPS");

// Written atomically.
void WriteMarkupsJson(const std::string& path, const std::vector<MarkupsCurve>& curves,
                      const std::string& coordinate_system = "LPS");

}  // namespace ddvnb
