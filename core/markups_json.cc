#include "core/markups_json.h"

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_text.h"

namespace ddvnb {

std::string MarkupsJson(const std::vector<MarkupsCurve>& curves, const std::string& coordinate_system) {
  if (coordinate_system != "LPS" && coordinate_system != "RAS")
    throw Error(Cat("markups: coordinate system must be LPS or RAS (got '", coordinate_system, "')"));
  nlohmann::ordered_json markups = nlohmann::ordered_json::array();
  for (const MarkupsCurve& curve : curves) {
    if (curve.points_mm.empty()) throw Error(Cat("markups: curve '", curve.name, "' has no points"));
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (size_t i = 0; i < curve.points_mm.size(); ++i) {
      const Eigen::Vector3d& p = curve.points_mm[i];
      if (!p.allFinite()) throw Error(Cat("markups: curve '", curve.name, "' point ", i, " is not finite"));
      nlohmann::ordered_json point = {{"id", std::to_string(i + 1)}, {"position", {p.x(), p.y(), p.z()}}};
      if (i == 0 && !curve.description.empty()) point["description"] = curve.description;
      point["locked"] = true;
      point["visibility"] = true;
      point["positionStatus"] = "defined";
      points.push_back(std::move(point));
    }
    for (const double channel : curve.color)
      if (!(channel >= 0 && channel <= 1)) throw Error(Cat("markups: curve '", curve.name, "' colour outside [0, 1]"));
    const nlohmann::ordered_json color = {curve.color[0], curve.color[1], curve.color[2]};
    markups.push_back({{"type", "Curve"},
                       {"name", curve.name},
                       {"coordinateSystem", coordinate_system},
                       {"coordinateUnits", "mm"},
                       {"locked", true},
                       {"labelFormat", "%N-%d"},
                       {"lastUsedControlPointNumber", curve.points_mm.size()},
                       {"controlPoints", points},
                       {"display",
                        {{"visibility", true},
                         {"opacity", 1.0},
                         {"color", color},
                         {"selectedColor", color},
                         {"propertiesLabelVisibility", false},
                         {"pointLabelsVisibility", false},
                         {"glyphScale", 0.5}}}});
  }
  return JsonText({{"@schema",
                    "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
                    "markups-schema-v1.0.3.json#"},
                   {"markups", markups}});
}

void WriteMarkupsJson(const std::string& path, const std::vector<MarkupsCurve>& curves,
                      const std::string& coordinate_system) {
  WriteFileAtomically(path, MarkupsJson(curves, coordinate_system));
}

}  // namespace ddvnb
