// Branch tables (ddvnb-sim airway --branches).
#include "sim/branch_table.h"
#include "tests/fuzz/loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return ddvnb::fuzz::Run(data, size, [](const std::string& text) { ddvnb::ParseBranchTable(text, "fuzz.csv"); });
}
