// TUM trajectories (--poses, --init-pose, --gt, --est, --gt-poses).
#include "core/trajectory_io.h"
#include "tests/fuzz/loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return ddvnb::fuzz::Run(data, size, [](const std::string& text) {
    const ddvnb::Trajectory trajectory = ddvnb::ParseTumTrajectory(text, "fuzz.txt");
    if (!trajectory.empty()) ddvnb::FormatTumTrajectory(trajectory);  // what was read writes back
  });
}
