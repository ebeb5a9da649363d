#pragma once
// The JSON files ddvnb writes (metrics reports, Slicer markups) as text: two-space indented, a newline at the end.
// A value JSON cannot hold comes out as null (a mean of nothing is NaN), and bytes that are not UTF-8 (a path in a
// description) as U+FFFD, instead of failing the run that made the figures.
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace ddvnb {

std::string JsonText(const nlohmann::ordered_json& value);

}  // namespace ddvnb
