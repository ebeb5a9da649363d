#include "core/markups_json.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// JSON is YAML: read back with yaml-cpp, a parser this project did not write.
TEST(MarkupsJsonTest, CurvesReadBackAsWritten) {
  const std::vector<MarkupsCurve> curves = {
      {"branch 3 \"RUL\"", {{-23.5, 184.125, -612.0}, {-24.0, 185.0, -620.5}}, {0.2, 0.4, 1.0}, "a\\b\nc"},
      {"estimate", {{1e-7, 600.0, 1234.5678}}, {1.0, 0.5, 0.0}, ""}};
  const YAML::Node root = YAML::Load(MarkupsJson(curves, "RAS"));
  ASSERT_TRUE(root["@schema"].IsScalar());
  EXPECT_NE(root["@schema"].as<std::string>().find("markups-schema-v1.0.3.json"), std::string::npos);
  ASSERT_EQ(root["markups"].size(), 2u);
  for (size_t c = 0; c < curves.size(); ++c) {
    const YAML::Node markup = root["markups"][c];
    EXPECT_EQ(markup["type"].as<std::string>(), "Curve");
    EXPECT_EQ(markup["name"].as<std::string>(), curves[c].name);
    EXPECT_EQ(markup["coordinateSystem"].as<std::string>(), "RAS");
    EXPECT_EQ(markup["coordinateUnits"].as<std::string>(), "mm");
    ASSERT_EQ(markup["controlPoints"].size(), curves[c].points_mm.size());
    for (size_t i = 0; i < curves[c].points_mm.size(); ++i) {
      const YAML::Node point = markup["controlPoints"][i];
      EXPECT_EQ(point["id"].as<std::string>(), std::to_string(i + 1));
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(point["position"][k].as<double>(), curves[c].points_mm[i][k], 1e-9 * std::max(1.0, std::abs(curves[c].points_mm[i][k])));
    }
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(markup["display"]["color"][k].as<double>(), curves[c].color[k]);
  }
  EXPECT_EQ(root["markups"][0]["controlPoints"][0]["description"].as<std::string>(), "a\\b\nc");
}

TEST(MarkupsJsonTest, RefusesWhatSlicerCouldNotLoad) {
  const auto curve = [](const std::string& name, std::vector<Eigen::Vector3d> points) {
    MarkupsCurve c;
    c.name = name;
    c.points_mm = std::move(points);
    return c;
  };
  EXPECT_ERROR_MENTIONS(MarkupsJson({curve("c", {{0, 0, 0}})}, "XYZ"), "LPS or RAS");
  EXPECT_ERROR_MENTIONS(MarkupsJson({curve("empty", {})}), "'empty'", "no points");
  EXPECT_ERROR_MENTIONS(MarkupsJson({curve("nan", {{0, 0, 0}, {0, std::nan(""), 0}})}), "'nan'", "point 1",
                        "not finite");
  MarkupsCurve red = curve("red", {{0, 0, 0}});
  red.color = {2.0, 0, 0};
  EXPECT_ERROR_MENTIONS(MarkupsJson({red}), "'red'", "colour");
}

}  // namespace
}  // namespace ddvnb
