#include "core/stderr_capture.h"

#include <unistd.h>

#include <cstdio>

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

// What a library writes on fd 2 (as FFmpeg and GStreamer do, below any C++ stream) stays inside the capture.
TEST(StderrCapture, WhatALibraryPrintsIsCapturedAndItsLastLineKept) {
  ::testing::internal::CaptureStderr();
  {
    StderrCapture capture;
    const char text[] = "[mov,mp4] first complaint\n  moov atom not found  \n\n";
    ASSERT_EQ(::write(2, text, sizeof(text) - 1), static_cast<ssize_t>(sizeof(text) - 1));
    std::fprintf(stderr, "%s", "");
    EXPECT_EQ(capture.LastLine(), "moov atom not found");
  }
  std::fprintf(stderr, "after\n");  // fd 2 is back where it was
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "after\n");
}

TEST(StderrCapture, ALongLineIsCutAndNothingIsEmpty) {
  StderrCapture capture;
  EXPECT_EQ(capture.LastLine(), "");
  const std::string line(400, 'x');
  ASSERT_EQ(::write(2, line.data(), line.size()), static_cast<ssize_t>(line.size()));
  EXPECT_EQ(capture.LastLine().size(), 160u);
}

}  // namespace
}  // namespace ddvnb
