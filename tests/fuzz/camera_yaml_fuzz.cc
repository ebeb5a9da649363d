// The camera YAML and, through it, the config reader every --config and --set goes through.
#include "core/camera.h"
#include "core/config.h"
#include "tests/fuzz/loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return ddvnb::fuzz::Run(data, size, [](const std::string& text) {
    const ddvnb::ConfigReader reader = ddvnb::ConfigReader::FromString(text, "fuzz.yaml");
    reader.EffectiveYaml();
    ddvnb::ReadCamera(reader, "fuzz.yaml");
  });
}
