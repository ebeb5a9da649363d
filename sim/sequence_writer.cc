#include "sim/sequence_writer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/mosaic.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/se3.h"
#include "core/trajectory_io.h"

namespace ddvnb {

std::string SequenceSummary::BriefReport() const {
  return Cat("sequence: ", frames, " frames in ", seconds, " s (", seconds > 0 ? frames / seconds : 0.0,
             " frames/s), ", empty_frames, " empty frames, ", too_deep_pixels, " pixels beyond 655.35 mm");
}

SequenceSummary WriteSequence(const SequenceScene& scene, const Camera& camera, const Trajectory& poses,
                              const std::string& out_dir, const SequenceOptions& options) {
  namespace fs = std::filesystem;
  const std::string name = options.name.empty() ? fs::path(out_dir).filename().string() : options.name;
  camera.Check("camera");
  if (poses.empty()) throw Error(Cat(name, ": no poses to render"));
  for (size_t i = 0; i < poses.size(); ++i)
    if (!IsValidPose(poses[i].world_from_cam, 1e-6))
      throw Error(Cat(name, ": pose ", i, " is not a finite rigid transform"));
  if (options.rgb && (!options.material || !options.rings)) throw Error("sequence: rgb needs a material");
  const cv::Mat1b& mask = options.scope_mask;
  if (!mask.empty() && (mask.cols != camera.width || mask.rows != camera.height))
    throw Error(Cat(name, ": the scope mask is ", mask.cols, "x", mask.rows, " but the camera is ", camera.width, "x",
                    camera.height));
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(out_dir);
  std::atomic<int> too_deep{0}, empty{0}, done{0};
  // Six evenly spaced frames (and their depth) make the sequence's preview.png.
  const std::vector<int> shown = EvenlySpacedFrames(static_cast<int>(poses.size()), 6);
  std::vector<cv::Mat3b> preview_rgb(shown.size()), preview_depth(shown.size());
  const bool artefacts = options.rgb && options.artefacts.Active();
  const std::vector<FrameArtefacts> plan =
      artefacts ? PlanArtefacts(options.artefacts, int(poses.size()), options.noise_seed * 1000003 + 0xA27EFAC7)
                : std::vector<FrameArtefacts>();
  ProgressBar bar(name, static_cast<int64_t>(poses.size()), "frame");
  std::mutex bar_mutex;
  ParallelFor(static_cast<int>(poses.size()), options.threads, [&](int i) {
    const std::string name = FrameName(i);
    const SurfaceView surface = scene.Render(camera, poses[i], options.rgb);
    cv::Mat3b frame;
    if (options.rgb) {
      // The texture and the rings are the tissue's, in the model's frame: the model pose places them where the
      // tissue around the scope carries them (exactly at the scope, to first order in the strain beyond).
      const uint64_t frame_seed = options.noise_seed * 1000003 + uint64_t(i);
      frame = ShadeFrame(surface, camera, poses[i].world_from_cam, *options.material, *options.rings, frame_seed);
      if (artefacts) {
        const Eigen::Isometry3d cam_from_previous =
            i > 0 ? Eigen::Isometry3d(scene.ScenePose(poses[i]).inverse() * scene.ScenePose(poses[i - 1]))
                  : Eigen::Isometry3d::Identity();
        frame = ApplyArtefacts(frame, surface.depth_mm, camera, cam_from_previous, options.artefacts, plan[i],
                               frame_seed ^ 0xDA4CF4A3E5ull);
      }
      if (!mask.empty()) {  // the video processor blacks out what lies beyond the rim, after the optics
        cv::Mat3b within(frame.size(), cv::Vec3b(0, 0, 0));
        frame.copyTo(within, mask);
        frame = within;
      }
      WriteImage((fs::path(out_dir) / "rgb" / name).string(), frame);
    }
    const auto slot = std::find(shown.begin(), shown.end(), i);
    if (slot != shown.end()) {
      preview_depth[slot - shown.begin()] = ColorizeDepth(surface.depth_mm, camera.far_mm * 0.5);
      preview_rgb[slot - shown.begin()] = frame;
    }
    if (cv::countNonZero(surface.depth_mm) == 0) ++empty;
    if (options.depth) too_deep += WriteDepthPng((fs::path(out_dir) / "depth" / name).string(), surface.depth_mm);
    const int finished = ++done;
    if (options.show_progress) {
      std::lock_guard<std::mutex> lock(bar_mutex);
      bar.Update(finished);
    }
  });
  if (options.show_progress) bar.Finish();

  std::vector<cv::Mat3b> tiles;
  for (const auto* row : {&preview_rgb, &preview_depth})
    for (const cv::Mat3b& tile : *row)
      if (!tile.empty()) tiles.push_back(tile);
  WriteImage((fs::path(out_dir) / "preview.png").string(),
             TileImages(tiles, static_cast<int>(tiles.size()) / (options.rgb ? 2 : 1), std::min(camera.width, 160)));

  std::string timestamps;
  for (const StampedPose& pose : poses) timestamps += FormatExact(pose.timestamp_s) + "\n";
  WriteFileAtomically((fs::path(out_dir) / "timestamps.txt").string(), timestamps);
  Camera written_camera = camera;
  written_camera.mask_path.clear();
  if (!mask.empty()) {
    written_camera.mask_path = (fs::path(out_dir) / "mask.png").string();
    WriteImage(written_camera.mask_path, mask);
  }
  SaveCamera(written_camera, (fs::path(out_dir) / "camera.yaml").string());
  if (artefacts) {
    std::string table = "frame,occluders,gain,dark\n";
    for (size_t i = 0; i < plan.size(); ++i)
      table += Cat(i, ",", plan[i].occluders.size(), ",", FormatExact(plan[i].gain), ",", plan[i].dark ? 1 : 0, "\n");
    WriteFileAtomically((fs::path(out_dir) / "artefacts.csv").string(), table);
  }
  if (scene.body()) {
    Trajectory body_poses = poses;
    for (StampedPose& pose : body_poses) pose.world_from_cam = scene.ScenePose(pose);
    WriteTumTrajectory((fs::path(out_dir) / "poses_body.txt").string(), body_poses);
  }
  WriteTumTrajectory((fs::path(out_dir) / "poses.txt").string(), poses);

  SequenceSummary summary;
  summary.frames = static_cast<int>(poses.size());
  summary.too_deep_pixels = too_deep;
  summary.empty_frames = empty;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary.empty_frames > 0) LogWarning(Cat(out_dir, ": ", summary.empty_frames, " frames see no surface"));
  if (summary.too_deep_pixels > 0)
    LogWarning(Cat(out_dir, ": ", summary.too_deep_pixels, " pixels deeper than 655.35 mm were written as 0"));
  return summary;
}

}  // namespace ddvnb
