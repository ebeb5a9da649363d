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
#include "sim/camera_path.h"

namespace ddvnb {

class ConfigReader;

inline constexpr const char* kGeneratorVersion = "ddvnb-sim 0.1 (airway 1, path 2, shading 2)";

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
  // The cases' airways, instead of generated ones: folders `ddvnb-sim airway` wrote (airway.ply and
  // centerline.yaml) or CT surfaces (STL, OBJ, PLY) to import, one case each; empty: generated from the seed.
  std::vector<std::string> airways;
  AirwayImportOptions import;
  AirwayGeneratorOptions airway;
  AirwayMesherOptions mesher;
  PathOptions path;

  void Check(const std::string& context = "dataset") const;
};

// The sim config: sections dataset (camera and airways are paths relative to the config file), airway, mesher,
// path, and centerline (for imported surfaces). With dataset.airways, dataset.cases may be left out.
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

// Per-case and per-sequence seeds derived from the dataset seed.
uint64_t CaseSeed(uint64_t dataset_seed, int case_index);
uint64_t SequenceSeed(uint64_t case_seed, int sequence_index);

}  // namespace ddvnb
