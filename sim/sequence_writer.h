#pragma once
// Writes one rendered sequence in the layout of DESIGN.md: rgb/000000.png (optional), depth/000000.png,
// poses.txt (TUM), timestamps.txt, camera.yaml. Every file is written atomically; poses.txt comes last, so a
// sequence without it is incomplete. Rendered from the body's airway (CT-to-body mismatch), poses.txt stays the
// truth in the model's frame (where on the CT the scope is) and poses_body.txt is the scope in the body. With
// artefacts, artefacts.csv says per frame what the frame has (occluders, gain, dark). With a scope mask the frames are
// black beyond the scope's rim, the mask is written as mask.png and camera.yaml names it; the depth stays the whole
// frame's (the truth of every pixel; what the scope shows is the mask's to say).
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/trajectory_io.h"
#include "sim/frame_artefacts.h"
#include "sim/frame_shader.h"
#include "sim/sequence_scene.h"

namespace ddvnb {

struct SequenceOptions {
  bool depth = true;
  bool rgb = false;
  const Material* material = nullptr;            // required with rgb
  const std::vector<RingedSegment>* rings = nullptr;
  uint64_t noise_seed = 0;                       // sensor noise of frame i uses (noise_seed, i)
  ArtefactOptions artefacts;                     // with rgb; planned from noise_seed
  cv::Mat1b scope_mask;                          // at the camera's size, 255 inside the rim; empty: the whole frame
  int threads = 1;
  bool show_progress = true;
  std::string name;  // the sequence's name in the progress bar and messages (default: out_dir's folder name)
};

struct SequenceSummary {
  int frames = 0;
  int too_deep_pixels = 0;   // deeper than the 16-bit PNG range, written as 0
  int empty_frames = 0;      // frames whose depth has no valid pixel (camera outside the lumen?)
  double seconds = 0;
  std::string BriefReport() const;
};

SequenceSummary WriteSequence(const SequenceScene& scene, const Camera& camera, const Trajectory& poses,
                              const std::string& out_dir, const SequenceOptions& options);

}  // namespace ddvnb
