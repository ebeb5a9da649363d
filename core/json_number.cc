#include "core/json_number.h"

#include <cmath>
#include <sstream>

namespace ddvnb {

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

}  // namespace ddvnb
