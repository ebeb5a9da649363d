// Test main: a fixed seed for every random source the tests use, quiet logs.
#include <unistd.h>

#include <cstdlib>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/log.h"
#include "tests/test_util.h"

namespace ddvnb::testing {

TempDir::TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "ddvnb";
  path_ = std::filesystem::temp_directory_path() / ("ddvnb-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace ddvnb::testing

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  std::srand(20241213);
  cv::theRNG().state = 20241213;
  ddvnb::SetLogLevel(ddvnb::LogLevel::kWarning);
  return RUN_ALL_TESTS();
}
