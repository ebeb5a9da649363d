#include "core/markups_json.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_number.h"

namespace ddvnb {
namespace {

std::string JsonString(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      quoted += escaped;
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

std::string JsonTriple(double a, double b, double c) {
  return Cat("[", JsonNumber(a), ", ", JsonNumber(b), ", ", JsonNumber(c), "]");
}

}  // namespace

std::string MarkupsJson(const std::vector<MarkupsCurve>& curves, const std::string& coordinate_system) {
  if (coordinate_system != "LPS" && coordinate_system != "RAS")
    throw Error(Cat("markups: coordinate system must be LPS or RAS (got '", coordinate_system, "')"));
  std::ostringstream json;
  json << "{\n  \"@schema\": "
          "\"https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
          "markups-schema-v1.0.3.json#\",\n  \"markups\": [";
  for (size_t c = 0; c < curves.size(); ++c) {
    const MarkupsCurve& curve = curves[c];
    if (curve.points_mm.empty()) throw Error(Cat("markups: curve '", curve.name, "' has no points"));
    json << (c ? "," : "") << "\n    {\n      \"type\": \"Curve\",\n      \"name\": " << JsonString(curve.name)
         << ",\n      \"coordinateSystem\": \"" << coordinate_system
         << "\",\n      \"coordinateUnits\": \"mm\",\n      \"locked\": true,\n      \"labelFormat\": \"%N-%d\""
         << ",\n      \"lastUsedControlPointNumber\": " << curve.points_mm.size() << ",\n      \"controlPoints\": [";
    for (size_t i = 0; i < curve.points_mm.size(); ++i) {
      const Eigen::Vector3d& p = curve.points_mm[i];
      if (!p.allFinite()) throw Error(Cat("markups: curve '", curve.name, "' point ", i, " is not finite"));
      json << (i ? "," : "") << "\n        {\"id\": \"" << i + 1 << "\", \"position\": " << JsonTriple(p.x(), p.y(), p.z())
           << (i == 0 && !curve.description.empty() ? ", \"description\": " + JsonString(curve.description) : "")
           << ", \"locked\": true, \"visibility\": true, \"positionStatus\": \"defined\"}";
    }
    for (const double channel : curve.color)
      if (!(channel >= 0 && channel <= 1)) throw Error(Cat("markups: curve '", curve.name, "' colour outside [0, 1]"));
    json << "\n      ],\n      \"display\": {\"visibility\": true, \"opacity\": 1.0, \"color\": "
         << JsonTriple(curve.color[0], curve.color[1], curve.color[2])
         << ", \"selectedColor\": " << JsonTriple(curve.color[0], curve.color[1], curve.color[2])
         << ", \"propertiesLabelVisibility\": false, \"pointLabelsVisibility\": false, \"glyphScale\": 0.5}\n    }";
  }
  json << "\n  ]\n}\n";
  return json.str();
}

void WriteMarkupsJson(const std::string& path, const std::vector<MarkupsCurve>& curves,
                      const std::string& coordinate_system) {
  WriteFileAtomically(path, MarkupsJson(curves, coordinate_system));
}

}  // namespace ddvnb
