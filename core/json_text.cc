#include "core/json_text.h"

#include <nlohmann/json.hpp>

namespace ddvnb {

std::string JsonText(const nlohmann::ordered_json& value) {
  return value.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace ddvnb
