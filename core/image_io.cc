#include "core/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ddvnb {
namespace {

// Decodes in memory so a missing file and a corrupt one give different messages.
cv::Mat Decode(const std::string& path, int flags) {
  const std::string bytes = ReadFile(path);
  if (bytes.empty()) throw Error(Cat(path, ": empty file"));
  const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat image;
  try {
    image = cv::imdecode(encoded, flags);
  } catch (const cv::Exception& e) {
    throw Error(Cat(path, ": cannot decode image (", e.msg, ")"));
  }
  if (image.empty()) throw Error(Cat(path, ": cannot decode image (truncated or not an image)"));
  return image;
}

std::string Extension(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) throw Error(Cat(path, ": image file name needs an extension (.png)"));
  return ext;
}

void Encode(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(Extension(path), image, bytes)) throw Error(Cat(path, ": cannot encode image"));
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

cv::Mat1f ReadDepthPng(const std::string& path, double depth_scale) {
  const cv::Mat raw = Decode(path, cv::IMREAD_UNCHANGED);
  if (raw.depth() != CV_16U || raw.channels() != 1)
    throw Error(Cat(path, ": depth must be a 16-bit one-channel PNG (got ", raw.channels(), " channel(s) of ",
                    raw.elemSize1() * 8, " bit)"));
  cv::Mat1f depth_mm;
  raw.convertTo(depth_mm, CV_32F, 1.0 / depth_scale);
  return depth_mm;
}

int WriteDepthPng(const std::string& path, const cv::Mat1f& depth_mm, double depth_scale) {
  cv::Mat_<uint16_t> raw(depth_mm.size());
  int too_deep = 0;
  for (int v = 0; v < depth_mm.rows; ++v) {
    for (int u = 0; u < depth_mm.cols; ++u) {
      const double scaled = std::round(double(depth_mm(v, u)) * depth_scale);
      if (!(scaled > 0)) {  // also NaN
        raw(v, u) = 0;
      } else if (scaled > 65535 || !std::isfinite(scaled)) {
        raw(v, u) = 0;
        ++too_deep;
      } else {
        raw(v, u) = static_cast<uint16_t>(scaled);
      }
    }
  }
  Encode(path, raw);
  return too_deep;
}

cv::Mat3b ReadColorImage(const std::string& path) {
  const cv::Mat image = Decode(path, cv::IMREAD_UNCHANGED);
  if (image.depth() != CV_8U) throw Error(Cat(path, ": frames must be 8-bit images"));
  cv::Mat3b bgr;
  switch (image.channels()) {
    case 1: cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR); break;
    case 3: bgr = image; break;
    case 4: cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR); break;
    default: throw Error(Cat(path, ": unsupported channel count ", image.channels()));
  }
  return bgr;
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw Error(Cat(path, ": refusing to write an empty image"));
  Encode(path, image);
}

cv::Mat CenterSquareResize(const cv::Mat& image, int size, int interpolation) {
  const int side = std::min(image.cols, image.rows);
  cv::Mat resized;
  cv::resize(image(cv::Rect((image.cols - side) / 2, (image.rows - side) / 2, side, side)), resized,
             cv::Size(size, size), 0, 0, interpolation);
  return resized;
}

std::string FrameName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", index);
  return name;
}

std::vector<std::string> FindSequenceFolders(const std::string& root, const std::vector<std::string>& entries) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(root)) throw Error(Cat(root, ": not a folder of sequences"));
  const auto holds_all = [&](const fs::path& folder) {
    return std::all_of(entries.begin(), entries.end(), [&](const std::string& entry) {
      return entry.back() == '/' ? fs::is_directory(folder / entry.substr(0, entry.size() - 1))
                                 : fs::exists(folder / entry);
    });
  };
  std::vector<std::string> folders;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_directory() && holds_all(entry.path())) folders.push_back(entry.path().string());
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) {
    std::string wanted;
    for (const std::string& entry : entries) wanted += (wanted.empty() ? "" : " and ") + entry;
    throw Error(Cat(root, ": no sequences (folders with ", wanted, ")"));
  }
  return folders;
}

cv::Mat1f ReadDepthPngOfSize(const std::string& path, int width, int height) {
  cv::Mat1f depth = ReadDepthPng(path);
  if (depth.cols != width || depth.rows != height)
    throw Error(Cat(path, ": depth is ", depth.cols, "x", depth.rows, " but the camera is ", width, "x", height));
  return depth;
}

std::vector<std::string> ListFrames(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw Error(Cat(dir, ": not a folder of frames"));
  std::vector<std::pair<int, std::string>> numbered;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() == 10 && name.substr(6) == ".png" &&
        std::all_of(name.begin(), name.begin() + 6, [](char c) { return c >= '0' && c <= '9'; }))
      numbered.emplace_back(std::stoi(name.substr(0, 6)), entry.path().string());
  }
  if (numbered.empty()) throw Error(Cat(dir, ": no frames named 000000.png, 000001.png, ..."));
  std::sort(numbered.begin(), numbered.end());
  for (size_t i = 0; i < numbered.size(); ++i)
    if (numbered[i].first != static_cast<int>(i))
      throw Error(Cat(dir, ": frames have a gap: ", FrameName(int(i)), " is missing"));
  std::vector<std::string> files;
  for (const auto& [index, path] : numbered) files.push_back(path);
  return files;
}

cv::Mat1b ReadMask(const std::string& path) {
  const cv::Mat image = Decode(path, cv::IMREAD_GRAYSCALE);
  return cv::Mat1b(image > 0);
}

}  // namespace ddvnb
