#include "train/frame_sequences.h"

#include <algorithm>
#include <filesystem>
#include <mutex>

#include "core/error.h"
#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "core/parallel.h"
#include "core/progress.h"

namespace ddvnb {
namespace fs = std::filesystem;

std::vector<FrameSequence> LoadFrameSequences(const std::string& root, int size, int threads) {
  const std::vector<std::string> folders = FindSequenceFolders(root, {"rgb/", "camera.yaml"});

  std::vector<FrameSequence> sequences;
  std::vector<FramePreparer> preparers;
  std::vector<std::vector<std::string>> files;
  int64_t total = 0;
  // Every sequence's layout and first frame first, so a bad one fails before minutes of decoding.
  for (const std::string& folder : folders) {
    const Camera camera = LoadCamera((fs::path(folder) / "camera.yaml").string());
    preparers.emplace_back(camera, size);
    files.push_back(ListFrames((fs::path(folder) / "rgb").string()));
    if (files.back().size() < 2) throw Error(Cat(folder, "/rgb: fewer than 2 frames"));
    preparers.back().Prepare(ReadColorImage(files.back().front()), files.back().front());
    FrameSequence s;
    s.path = folder;
    s.camera = preparers.back().SquareCamera();
    s.preparer = std::make_shared<FramePreparer>(preparers.back());
    s.mask = preparers.back().SquareMask();
    s.frames.resize(files.back().size());
    total += static_cast<int64_t>(files.back().size());
    sequences.push_back(std::move(s));
  }
  ProgressBar bar("loading frames", total, "frame");
  int64_t done = 0;
  std::mutex bar_mutex;
  for (size_t k = 0; k < sequences.size(); ++k)
    ParallelFor(static_cast<int>(files[k].size()), threads, [&](int i) {
      sequences[k].frames[i] = preparers[k].Prepare(ReadColorImage(files[k][i]), files[k][i]);
      const std::lock_guard<std::mutex> lock(bar_mutex);
      bar.Update(++done);
    });
  bar.Finish();
  return sequences;
}

}  // namespace ddvnb
