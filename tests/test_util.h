#pragma once
// Helpers shared by the tests: a fresh temporary folder per test, a pinhole camera, and expecting an Error whose
// message contains given words.
#include <filesystem>
#include <initializer_list>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/error.h"

namespace ddvnb::testing {

// A new empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::string Path(const std::string& name = "") const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// A pinhole camera without a lens or a mask (near and far as Camera's defaults).
inline Camera PinholeCamera(int width, int height, double fx, double fy, double cx, double cy) {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = fx;
  camera.fy = fy;
  camera.cx = cx;
  camera.cy = cy;
  return camera;
}

}  // namespace ddvnb::testing

// Expects `statement` to throw ddvnb::Error (or a subclass) whose message contains every given word.
#define EXPECT_ERROR_MENTIONS(statement, ...)                                                        \
  do {                                                                                               \
    try {                                                                                            \
      statement;                                                                                     \
      ADD_FAILURE() << "expected an Error from: " #statement;                                       \
    } catch (const ddvnb::Error& error) {                                                            \
      for (const std::string& word : std::initializer_list<std::string>{__VA_ARGS__}) EXPECT_THAT(error.what(), ::testing::HasSubstr(word)); \
    }                                                                                                \
  } while (0)
