#include "core/image_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <zlib.h>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ddvnb {
namespace {

uint32_t BigEndian32(const std::string& bytes, size_t at) {
  const auto byte = [&](size_t i) { return uint32_t(static_cast<unsigned char>(bytes[at + i])); };
  return byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3);
}

// Decodes in memory so a missing file and a corrupt one give different messages.
cv::Mat Decode(const std::string& path, int flags) {
  const std::string bytes = ReadFile(path);
  if (bytes.empty()) throw Error(Cat(path, ": empty file"));
  if (bytes.compare(0, 8, kPngSignature, 8) == 0) CheckPngChunks(bytes, path);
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

void CheckPngChunks(const std::string& bytes, const std::string& path) {
  const auto bad = [&](const std::string& why) { return Error(Cat(path, ": damaged PNG (", why, ")")); };
  if (bytes.compare(0, 8, kPngSignature, 8) != 0) throw bad("no PNG signature");
  size_t at = 8;
  while (true) {
    if (bytes.size() - at < 12) throw bad(Cat("truncated: it ends at byte ", bytes.size(), " without an IEND chunk"));
    const uint32_t length = BigEndian32(bytes, at);
    const std::string type = bytes.substr(at + 4, 4);
    if (length > 0x7fffffffu || bytes.size() - at - 12 < length)
      throw bad(Cat("truncated: chunk ", type, " at byte ", at, " runs past the end of the file"));
    const uint32_t stored = BigEndian32(bytes, at + 8 + length);
    const uint32_t computed = static_cast<uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + at + 4), static_cast<uInt>(length + 4)));
    if (stored != computed) throw bad(Cat("chunk ", type, " at byte ", at, " fails its CRC"));
    if (type == "IEND") return;
    at += 12 + length;
  }
}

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

std::string LowercaseExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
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
