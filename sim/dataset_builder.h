#pragma once
// Simulated datasets: N airway cases ("patients") x M bronchoscope sequences each, in the layout of DESIGN.md.
// One config (configs/sim/*.yaml) describes everything; the same config gives the same bytes.
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"
#include "sim/airway_generator.h"
#include "sim/airway_import.h"
#include "sim/airway_mesher.h"
#include "sim/body_motion.h"
#include "sim/camera_path.h"
#include "sim/frame_artefacts.h"
#include "sim/scope_mask.h"

namespace ddvnb {

class ConfigReader;

inline constexpr const char* kGeneratorVersion = "ddvnb-sim 0.1 (airway 1, path 2, shading 3)";

struct DatasetOptions {
  int cases = 1;
  int sequences_per_case = 1;
  // The index of each case's first sequence: sequences first_sequence .. first_sequence + sequences_per_case - 1
  // are written, each as the dataset of more sequences per case writes it (held-out paths in the same airways).
  int first_sequence = 0;
  uint64_t seed = 0;
  std::string style = "patient";   // frame style of the realistic domain
  bool rgb = true, depth = true;
  Camera camera;                   // nominal camera at the dataset's resolution
  double intrinsics_jitter = 0.0;  // focal lengths of each sequence scaled by 1 +- this (varied intrinsics)
  std::string backend = "raycast";
  bool smooth_normals = true;      // shade with the vertex normals interpolated (RendererOptions)
  // Of a dataset written in shards (several jobs of a cluster array): only the cases c with c % shard_count ==
  // shard_index are written, as the whole dataset writes them (MergeDatasetShards puts the shards together).
  int shard_index = 0, shard_count = 1;
  // The cases' airways, instead of generated ones: folders `ddvnb-sim airway` wrote (airway.ply and
  // centerline.yaml) or CT surfaces (STL, OBJ, PLY) to import, one case each; empty: generated from the seed.
  std::vector<std::string> airways;
  AirwayImportOptions import;
  AirwayGeneratorOptions airway;
  AirwayMesherOptions mesher;
  PathOptions path;
  // CT-to-body mismatch: each case's frames rendered from its airway deformed (static deformation drawn per case)
  // and breathing; its airway.ply stays the model. Off by default.
  BodyMotionOptions mismatch;
  ArtefactOptions artefacts;  // of the realistic frames (rgb); off by default
  // The scope's image area drawn on every frame (round or octagonal, black beyond the rim); off by default. A
  // dataset camera whose camera.yaml names its own mask has that instead (camera_mask), not both.
  ScopeMaskOptions scope_mask;
  cv::Mat1b camera_mask;  // the camera's own mask at the dataset's size (ReadDatasetOptions reads it); empty: none

  void Check(const std::string& context = "dataset") const;
};

// The sim config: sections dataset (camera and airways are paths relative to the config file), airway, mesher,
// path, centerline (for imported surfaces), mismatch (BodyMotionOptions' fields), artefacts (ArtefactOptions') and
// scope_mask (ScopeMaskOptions'). With dataset.airways, dataset.cases may be left out.
DatasetOptions ReadDatasetOptions(const ConfigReader& config);

// Meshes `tree` and writes DIR/airway.ply, DIR/centerline.yaml and DIR/centerline.mrk.json (for 3D Slicer).
TriangleMesh WriteAirway(const AirwayTree& tree, const AirwayMesherOptions& options, const std::string& dir);

struct DatasetSummary {
  int cases = 0, sequences = 0, frames = 0;
  double seconds = 0;
  std::string BriefReport() const;
};

// Writes <root>/<case>/... and, last, <root>/dataset.yaml and the effective config <root>/config.yaml, all into a
// temporary folder that then replaces <root> (WriteFolderAtomically: an earlier dataset there is replaced whole,
// any other non-empty folder refused).
DatasetSummary BuildDataset(const DatasetOptions& options, const std::string& root, const std::string& effective_yaml,
                            int threads);

// "I/N" (--shard): shard I of N, 0 <= I < N. Error naming `flag` otherwise.
std::pair<int, int> ParseShard(const std::string& text, const std::string& flag);

// Writes into `root` (as BuildDataset) the dataset whose shards the `shards` folders hold: each written with
// --shard I/N of one config (config.yaml byte for byte) and generator version, every I of N once, their cases
// together every case of the dataset once. The same bytes as the dataset written whole. Error naming the shard
// folder and what is wrong otherwise (nothing is written then).
DatasetSummary MergeDatasetShards(const std::vector<std::string>& shards, const std::string& root);

// Per-case and per-sequence seeds derived from the dataset seed.
uint64_t CaseSeed(uint64_t dataset_seed, int case_index);
uint64_t SequenceSeed(uint64_t case_seed, int sequence_index);

}  // namespace ddvnb
