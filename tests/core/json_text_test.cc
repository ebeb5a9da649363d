#include "core/json_text.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace ddvnb {
namespace {

TEST(JsonText, ReadsBackAsWrittenWithNullForWhatJsonCannotHold) {
  nlohmann::ordered_json report;
  report["third"] = 1.0 / 3;
  report["tiny"] = 1e-12;
  report["frames"] = 7;
  report["mean_of_nothing"] = std::numeric_limits<double>::quiet_NaN();
  report["infinite"] = -std::numeric_limits<double>::infinity();
  report["rows"] = {{{"from_mm", 0}, {"to_mm", 10.5}}};
  const std::string text = JsonText(report);
  ASSERT_EQ(text.back(), '\n');
  EXPECT_EQ(text.rfind("{\n  \"third\": ", 0), 0u) << text;  // indented, keys in the order written
  const nlohmann::json back = nlohmann::json::parse(text);
  EXPECT_EQ(back["third"].get<double>(), 1.0 / 3);  // every digit: a figure read back is the one computed
  EXPECT_EQ(back["tiny"].get<double>(), 1e-12);
  EXPECT_TRUE(back["frames"].is_number_integer());
  EXPECT_TRUE(back["mean_of_nothing"].is_null());
  EXPECT_TRUE(back["infinite"].is_null());
  EXPECT_EQ(back["rows"][0]["to_mm"].get<double>(), 10.5);
}

TEST(JsonText, BytesThatAreNotUtf8BecomeTheReplacementCharacter) {
  const std::string latin1_path = "/data/patient_\xe9/rgb";  // e-acute in Latin-1: not UTF-8
  const nlohmann::json back = nlohmann::json::parse(JsonText({{"description", latin1_path}}));
  EXPECT_EQ(back["description"].get<std::string>(), "/data/patient_\xef\xbf\xbd/rgb");
  EXPECT_EQ(nlohmann::json::parse(JsonText({{"quoted", "a \"b\"\n\\"}}))["quoted"].get<std::string>(), "a \"b\"\n\\");
}

}  // namespace
}  // namespace ddvnb
