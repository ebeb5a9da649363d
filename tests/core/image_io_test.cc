#include "core/image_io.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(ImageIo, DepthRoundTripWithinOneStep) {
  testing::TempDir dir;
  cv::Mat1f depth(32, 48);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) depth(v, u) = 1.0f + 4.123f * u + 7.77f * v;  // a ramp, mm
  depth(3, 5) = 0.0f;                    // invalid stays invalid
  depth(4, 5) = std::nanf("");           // NaN is invalid
  depth(5, 5) = 700.0f;                  // deeper than 655.35 mm
  const int too_deep = WriteDepthPng(dir.Path("d.png"), depth);
  EXPECT_EQ(too_deep, 1);
  const cv::Mat1f back = ReadDepthPng(dir.Path("d.png"));
  ASSERT_EQ(back.size(), depth.size());
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      if ((v == 3 || v == 4 || v == 5) && u == 5) {
        EXPECT_EQ(back(v, u), 0.0f);
      } else {
        EXPECT_NEAR(back(v, u), depth(v, u), 0.5 / kDepthScale + 1e-5);
      }
    }
}

TEST(ImageIo, DepthScaleIsTheDesignOne) {
  // 12.34 mm must be stored as the integer 1234.
  testing::TempDir dir;
  cv::Mat1f depth(1, 1, 12.34f);
  WriteDepthPng(dir.Path("d.png"), depth);
  const cv::Mat raw = cv::imread(dir.Path("d.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 1234);
}

TEST(ImageIo, TruncatedPngIsAClearError) {
  testing::TempDir dir;
  WriteDepthPng(dir.Path("d.png"), cv::Mat1f(64, 64, 10.0f));
  const std::string bytes = ReadFile(dir.Path("d.png"));
  WriteFileAtomically(dir.Path("cut.png"), bytes.substr(0, bytes.size() / 2));
  // The one line is all a user sees: before the chunks were checked, libpng printed its own complaint too.
  ::testing::internal::CaptureStderr();
  EXPECT_ERROR_MENTIONS(ReadDepthPng(dir.Path("cut.png")), "cut.png", "damaged PNG", "truncated");
  EXPECT_ERROR_MENTIONS(ReadColorImage(dir.Path("cut.png")), "cut.png", "damaged PNG");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_ERROR_MENTIONS(ReadDepthPng(dir.Path("absent.png")), "absent.png");
}

TEST(ImageIo, APngWhoseDataChangedFailsItsChunkCrc) {
  testing::TempDir dir;
  WriteDepthPng(dir.Path("d.png"), cv::Mat1f(64, 64, 10.0f));
  const std::string intact = ReadFile(dir.Path("d.png"));
  std::string bytes = intact;
  const size_t idat = bytes.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  EXPECT_NO_THROW(CheckPngChunks(bytes, "d.png"));
  bytes[idat + 6] = static_cast<char>(bytes[idat + 6] ^ 0x01);
  EXPECT_ERROR_MENTIONS(CheckPngChunks(bytes, "flipped.png"), "flipped.png", "IDAT", "fails its CRC");
  EXPECT_ERROR_MENTIONS(CheckPngChunks(intact.substr(0, intact.size() - 12), "no_end.png"), "no_end.png",
                        "without an IEND");
}

TEST(ImageIo, EightBitImageIsNotDepth) {
  testing::TempDir dir;
  WriteImage(dir.Path("rgb.png"), cv::Mat3b(8, 8, cv::Vec3b(1, 2, 3)));
  EXPECT_ERROR_MENTIONS(ReadDepthPng(dir.Path("rgb.png")), "rgb.png", "16-bit");
}

TEST(ImageIo, ColorRoundTripIsExact) {
  testing::TempDir dir;
  cv::Mat3b image(16, 24);
  cv::randu(image, 0, 255);
  WriteImage(dir.Path("frame.png"), image);
  const cv::Mat3b back = ReadColorImage(dir.Path("frame.png"));
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
}

TEST(ImageIo, WritesLeaveNoTemporaryBehind) {
  testing::TempDir dir;
  WriteImage(dir.Path("a/b/frame.png"), cv::Mat3b(4, 4));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.Path("a/b"))) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "frame.png");
  }
  EXPECT_EQ(files, 1);
}

TEST(ImageIo, SequenceFoldersHoldEveryEntryWithFoldersAsFolders) {
  testing::TempDir dir;
  namespace fs = std::filesystem;
  for (const char* d : {"a/seq_1/rgb", "a/seq_0/rgb", "b/seq_2/rgb", "c/seq_3"}) fs::create_directories(dir.Path(d));
  for (const char* f : {"a/seq_1/camera.yaml", "a/seq_0/camera.yaml", "c/seq_3/camera.yaml", "c/seq_3/rgb"})
    std::ofstream(dir.Path(f)) << "x";
  // b/seq_2 has no camera.yaml; c/seq_3's rgb is a file, not a folder.
  EXPECT_EQ(FindSequenceFolders(dir.Path(), {"rgb/", "camera.yaml"}),
            (std::vector<std::string>{dir.Path("a/seq_0"), dir.Path("a/seq_1")}));
  EXPECT_ERROR_MENTIONS(FindSequenceFolders(dir.Path("b"), {"rgb/", "camera.yaml"}), "no sequences",
                        "rgb/ and camera.yaml");
  EXPECT_ERROR_MENTIONS(FindSequenceFolders(dir.Path("missing"), {"rgb/"}), "missing", "not a folder");
}

TEST(ImageIo, DepthOfTheWrongSizeIsNamed) {
  testing::TempDir dir;
  WriteDepthPng(dir.Path("000000.png"), cv::Mat1f(32, 48, 10.0f));
  EXPECT_EQ(ReadDepthPngOfSize(dir.Path("000000.png"), 48, 32).size(), cv::Size(48, 32));
  EXPECT_ERROR_MENTIONS(ReadDepthPngOfSize(dir.Path("000000.png"), 64, 64), "000000.png", "48x32", "64x64");
}

}  // namespace
}  // namespace ddvnb
