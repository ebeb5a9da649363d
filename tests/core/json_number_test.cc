#include "core/json_number.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

TEST(JsonNumber, TenSignificantDigitsAndNullForWhatJsonCannotWrite) {
  EXPECT_EQ(JsonNumber(0), "0");
  EXPECT_EQ(JsonNumber(-2.5), "-2.5");
  EXPECT_EQ(JsonNumber(1.0 / 3), "0.3333333333");
  EXPECT_EQ(JsonNumber(1e-12), "1e-12");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
}

}  // namespace
}  // namespace ddvnb
