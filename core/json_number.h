#pragma once
// Numbers in the JSON reports: 10 significant digits, and null for a value that is not finite (a mean of
// nothing is NaN, which JSON cannot write).
#include <string>

namespace ddvnb {

std::string JsonNumber(double value);

}  // namespace ddvnb
