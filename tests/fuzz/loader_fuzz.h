#pragma once
// libFuzzer entry points of the loaders a user's files reach first. A loader may refuse its input only with
// ddvnb::Error (the one line a user gets); any other exception, a crash, a hang or a sanitizer report is a defect.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"

namespace ddvnb::fuzz {

// Runs `load` on the fuzzer's bytes as text; an Error is the loader's answer, anything else escapes and aborts.
template <typename Load>
int Run(const uint8_t* data, size_t size, Load load) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    load(text);
  } catch (const ddvnb::Error&) {
  }
  return 0;
}

}  // namespace ddvnb::fuzz
