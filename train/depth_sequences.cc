#include "train/depth_sequences.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/progress.h"

namespace ddvnb {
namespace fs = std::filesystem;

std::vector<DepthSequence> LoadDepthSequences(const std::string& root, int size) {
  if (!fs::is_directory(root)) throw Error(Cat(root, ": not a dataset folder"));
  std::vector<std::string> folders;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_directory() && fs::exists(entry.path() / "poses.txt") && fs::is_directory(entry.path() / "depth"))
      folders.push_back(entry.path().string());
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) throw Error(Cat(root, ": no sequences (folders with poses.txt and depth/)"));
  std::vector<DepthSequence> sequences;
  std::vector<Camera> full_cameras;  // at the files' resolution
  // Check every sequence's layout first, so a bad one fails before minutes of decoding.
  for (const std::string& folder : folders) {
    DepthSequence s;
    s.path = folder;
    const Camera camera = LoadCamera((fs::path(folder) / "camera.yaml").string());
    s.camera = camera.CenterSquare(size);
    s.poses = ReadTumTrajectory((fs::path(folder) / "poses.txt").string());
    const std::vector<std::string> files = ListFrames((fs::path(folder) / "depth").string());
    if (files.size() != s.poses.size())
      throw Error(Cat(folder, ": ", files.size(), " depth maps but poses.txt has ", s.poses.size(), " poses"));
    const cv::Mat1f first = ReadDepthPng(files.front());
    if (first.cols != camera.width || first.rows != camera.height)
      throw Error(Cat(files.front(), ": depth is ", first.cols, "x", first.rows, " but camera.yaml says ", camera.width,
                      "x", camera.height));
    sequences.push_back(std::move(s));
    full_cameras.push_back(camera);
  }
  int64_t total = 0;
  for (const DepthSequence& s : sequences) total += static_cast<int64_t>(s.poses.size());
  ProgressBar bar("loading depth", total, "frame");
  int64_t done = 0;
  for (size_t k = 0; k < sequences.size(); ++k) {
    DepthSequence& s = sequences[k];
    const Camera& camera = full_cameras[k];
    for (const std::string& file : ListFrames((fs::path(s.path) / "depth").string())) {
      const cv::Mat1f depth = ReadDepthPng(file);
      if (depth.cols != camera.width || depth.rows != camera.height)
        throw Error(Cat(file, ": depth is ", depth.cols, "x", depth.rows, " but camera.yaml says ", camera.width, "x",
                        camera.height));
      s.depth.push_back(CenterSquareResize(depth, size, cv::INTER_NEAREST));
      bar.Update(++done);
    }
  }
  bar.Finish();
  return sequences;
}

}  // namespace ddvnb
