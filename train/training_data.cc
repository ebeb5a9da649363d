#include "train/training_data.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/error.h"
#include "core/log.h"

namespace ddvnb {
namespace fs = std::filesystem;

std::string DatasetGeneratorVersion(const std::string& root) {
  fs::path folder = fs::absolute(root).lexically_normal();
  if (!folder.has_filename()) folder = folder.parent_path();  // "data/" -> "data"
  for (int up = 0; up <= 2; ++up, folder = folder.parent_path()) {  // the parent of "/" is "/"
    const fs::path meta = folder / "dataset.yaml";
    if (fs::exists(meta))
      return ConfigReader::FromFile(meta.string()).Get<std::string>("generator_version", "unrecorded");
  }
  return "none";
}

void CheckRunFolder(const std::string& checkpoint_path, bool resume) {
  const bool there = fs::exists(checkpoint_path);
  if (resume && !there) throw Error(Cat(checkpoint_path, ": nothing to resume"));
  if (!resume && there)
    throw Error(Cat(fs::path(checkpoint_path).parent_path().string(), " holds a training already (",
                    fs::path(checkpoint_path).filename().string(),
                    "): --resume to go on with it, or move it away to start again"));
}

void RecordTrainingData(const std::string& out_dir, const std::vector<TrainingDataSource>& sources, bool resume) {
  const std::string path = (fs::path(out_dir) / "training_data.yaml").string();
  std::vector<std::string> versions;
  for (const TrainingDataSource& s : sources) versions.push_back(DatasetGeneratorVersion(s.root));

  if (resume && fs::exists(path)) {
    const ConfigReader record = ConfigReader::FromFile(path);
    const std::string retrain = ": this run was trained on other data; train into a new --out";
    std::vector<std::string> roles;
    for (const TrainingDataSource& s : sources) roles.push_back(s.role);
    for (const std::string& role : record.Keys())
      if (std::find(roles.begin(), roles.end(), role) == roles.end())
        throw Error(Cat(path, ": ", role, " is recorded but this run has no ", role, " data", retrain));
    for (size_t i = 0; i < sources.size(); ++i) {
      const TrainingDataSource& s = sources[i];
      if (!record.Has(s.role)) throw Error(Cat(path, ": no ", s.role, " data recorded but this run has some", retrain));
      const ConfigReader recorded = record.Section(s.role);
      const std::string version = recorded.Get<std::string>("generator_version");
      if (version != versions[i])
        throw Error(Cat(path, ": ", s.role, ".generator_version is '", version, "' but ", s.root, " is '",
                        versions[i], "'", retrain));
      const int64_t frames = recorded.Get<int64_t>("frames");
      if (frames != s.frames)
        throw Error(Cat(path, ": ", s.role, ".frames is ", frames, " but ", s.root, " gives ", s.frames, retrain));
    }
    return;
  }
  if (resume) LogWarning(Cat(path, ": missing (a run started before data was recorded); recording this run's data"));
  YAML::Emitter out;
  out << YAML::BeginMap;
  for (size_t i = 0; i < sources.size(); ++i) {
    out << YAML::Key << sources[i].role << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "root" << YAML::Value << sources[i].root;
    out << YAML::Key << "generator_version" << YAML::Value << versions[i];
    out << YAML::Key << "frames" << YAML::Value << sources[i].frames;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

}  // namespace ddvnb
