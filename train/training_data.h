#pragma once
// What a training run was trained on, recorded as OUT/training_data.yaml beside its checkpoint, so that a resume
// on other data (another simulator version, another dataset) is refused instead of silently training one net on
// two datasets.
#include <cstdint>
#include <string>
#include <vector>

namespace ddvnb {

class ConfigReader;

struct TrainingDataSource {
  std::string role;    // the trainer's name for it: "real", "virtual", "validation", "data"
  std::string root;    // as the user gave it (recorded for people, not compared: data may move)
  int64_t frames = 0;  // frames the trainer took from it
};

// The generator_version of the ddvnb-sim dataset holding `root` (the dataset.yaml in root or up to two folders
// above it: a dataset, a case or a sequence), "unrecorded" for a dataset from before versions were recorded, and
// "none" when there is no dataset.yaml (e.g. real videos).
std::string DatasetGeneratorVersion(const std::string& root);

// What identifies the content of the data at `root` (a folder, or a video file): its files' count, bytes and a
// CRC-32 over every file's relative path, size and content CRC.
std::string DataFingerprint(const std::string& root);

// A run folder holds one training: a resume needs its checkpoint, and a fresh run refuses a folder that holds one
// (it would overwrite the weights and leave the old run's kept epochs and mosaics beside its own). Throws Error.
void CheckRunFolder(const std::string& checkpoint_path, bool resume);

// A resumed run trains on with the config it started with: `config` against the one the run saved at its start
// (saved_config_path), key by key, numbers by value. Only train.epochs (a run extended) and device (moved to another
// machine) may differ; any other difference is an Error naming the key and both values: it would make a net of
// two recipes whose saved config names only the second.
void CheckResumedConfig(const std::string& saved_config_path, const ConfigReader& config);

// A fresh run writes OUT/training_data.yaml (atomically). A resumed run compares its data with the record, role
// by role (the roles, each one's generator version, frame count and content fingerprint), and throws an Error naming the file and the
// field that differ; a resumed run started before records existed gets one, with a warning.
void RecordTrainingData(const std::string& out_dir, const std::vector<TrainingDataSource>& sources, bool resume);

}  // namespace ddvnb
