#include "train/depth_sequences.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/progress.h"
#include "nets/depth_prediction.h"
#include "train/frame_sequences.h"

namespace ddvnb {
namespace fs = std::filesystem;

namespace {
// The poses that relate one frame's geometry to another's: a sequence rendered from a body that deforms away from
// the model (CT-to-body mismatch) has them in poses_body.txt; poses.txt is then where on the model the scope is.
std::string GeometryPosesFile(const std::string& folder) {
  const fs::path body = fs::path(folder) / "poses_body.txt";
  return fs::exists(body) ? body.string() : (fs::path(folder) / "poses.txt").string();
}
}  // namespace

std::vector<DepthSequence> LoadDepthSequences(const std::string& root, int size) {
  const std::vector<std::string> folders = FindSequenceFolders(root, {"poses.txt", "depth/"});
  std::vector<DepthSequence> sequences;
  std::vector<FramePreparer> preparers;         // camera.yaml's: a file's depth map as the nets' input
  std::vector<std::vector<std::string>> files;  // per sequence
  // Check every sequence's layout first, so a bad one fails before minutes of decoding.
  for (const std::string& folder : folders) {
    DepthSequence s;
    s.path = folder;
    const Camera camera = LoadCamera((fs::path(folder) / "camera.yaml").string());
    preparers.emplace_back(camera, size);
    s.camera = preparers.back().SquareCamera();
    const std::string poses = GeometryPosesFile(folder);
    s.poses = ReadTumTrajectory(poses);
    files.push_back(ListFrames((fs::path(folder) / "depth").string()));
    if (files.back().size() != s.poses.size())
      throw Error(Cat(folder, ": ", files.back().size(), " depth maps but ", fs::path(poses).filename().string(),
                      " has ", s.poses.size(), " poses"));
    ReadDepthPngOfSize(files.back().front(), camera.width, camera.height);
    sequences.push_back(std::move(s));
  }
  int64_t total = 0;
  for (const DepthSequence& s : sequences) total += static_cast<int64_t>(s.poses.size());
  ProgressBar bar("loading depth", total, "frame");
  int64_t done = 0;
  for (size_t k = 0; k < sequences.size(); ++k)
    for (const std::string& file : files[k]) {
      sequences[k].depth.push_back(preparers[k].PrepareDepth(ReadDepthPng(file), file));
      bar.Update(++done);
    }
  bar.Finish();
  return sequences;
}

std::vector<DepthSequence> LoadEstimatedDepthSequences(const std::string& root, int size, ResnetGenerator g_depth,
                                                       double z_max_mm, torch::Device device, int threads) {
  const std::vector<FrameSequence> videos = LoadFrameSequences(root, size, threads);
  std::vector<DepthSequence> sequences;
  int64_t total = 0;
  for (const FrameSequence& video : videos) {
    DepthSequence s;
    s.path = video.path;
    s.camera = video.camera;
    const std::string poses = GeometryPosesFile(video.path);
    if (!fs::exists(poses)) throw Error(Cat(poses, ": missing (training on estimated depth needs the true poses)"));
    s.poses = ReadTumTrajectory(poses);
    if (s.poses.size() != video.frames.size())
      throw Error(Cat(poses, ": ", s.poses.size(), " poses but rgb/ has ", video.frames.size(), " frames"));
    total += static_cast<int64_t>(video.frames.size());
    sequences.push_back(std::move(s));
  }
  g_depth->to(device);
  g_depth->eval();
  ProgressBar bar("estimating depth", total, "frame");
  int64_t done = 0;
  constexpr size_t kBatch = 16;
  for (size_t k = 0; k < videos.size(); ++k) {
    const std::vector<cv::Mat3b>& frames = videos[k].frames;
    for (size_t begin = 0; begin < frames.size(); begin += kBatch) {
      const size_t end = std::min(frames.size(), begin + kBatch);
      const std::vector<cv::Mat1f> depth =
          PredictDepth(g_depth, std::vector<cv::Mat3b>(frames.begin() + begin, frames.begin() + end), z_max_mm, device);
      sequences[k].depth.insert(sequences[k].depth.end(), depth.begin(), depth.end());
      done += static_cast<int64_t>(depth.size());
      bar.Update(done);
    }
  }
  bar.Finish();
  return sequences;
}

}  // namespace ddvnb
