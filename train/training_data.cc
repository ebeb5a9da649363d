#include "train/training_data.h"

#include <yaml-cpp/yaml.h>

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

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

std::string DataFingerprint(const std::string& root) {
  std::vector<fs::path> files;
  if (fs::is_directory(root)) {
    for (const auto& entry : fs::recursive_directory_iterator(root))
      if (entry.is_regular_file()) files.push_back(entry.path());
  } else if (fs::is_regular_file(root)) {
    files.push_back(root);  // a video
  }
  std::sort(files.begin(), files.end());
  uLong digest = crc32(0, nullptr, 0);
  uint64_t total = 0;
  std::vector<char> buffer(1 << 20);
  for (const fs::path& file : files) {
    const std::string name = fs::is_directory(root) ? file.lexically_relative(root).generic_string() : "";
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(Cat(file.string(), ": cannot open for reading"));
    uLong content = crc32(0, nullptr, 0);
    uint64_t size = 0;
    while (in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      const auto n = static_cast<uInt>(in.gcount());
      content = crc32(content, reinterpret_cast<const Bytef*>(buffer.data()), n);
      size += n;
    }
    const std::string record = Cat(name, '\0', size, '\0', content, '\n');
    digest = crc32(digest, reinterpret_cast<const Bytef*>(record.data()), static_cast<uInt>(record.size()));
    total += size;
  }
  char hex[9];
  std::snprintf(hex, sizeof(hex), "%08lx", static_cast<unsigned long>(digest));
  return Cat(files.size(), " files, ", total, " bytes, crc32 ", hex);
}

namespace {

bool SameScalar(const std::string& a, const std::string& b) {
  if (a == b) return true;
  // 2.0e-4 and 0.0002 are one learning rate.
  char *end_a = nullptr, *end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  return !a.empty() && !b.empty() && *end_a == '\0' && *end_b == '\0' && x == y;
}

std::string Show(const YAML::Node& node) {
  if (!node) return "absent";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

struct Difference {
  std::string key;  // dotted; "" when the two agree
  YAML::Node was, now;
};

// The first key (in `was`'s order, then `now`'s) where the two configs differ, outside the keys free to change.
Difference FirstDifference(const YAML::Node& was, const YAML::Node& now, const std::string& key,
                           const std::set<std::string>& free) {
  if (free.count(key)) return {};
  if (was && now && was.IsMap() && now.IsMap()) {
    std::vector<std::string> keys;
    for (const auto& entry : was) keys.push_back(entry.first.Scalar());
    for (const auto& entry : now)
      if (!was[entry.first.Scalar()]) keys.push_back(entry.first.Scalar());
    for (const std::string& k : keys) {
      Difference d = FirstDifference(was[k], now[k], key.empty() ? k : key + "." + k, free);
      if (!d.key.empty()) return d;
    }
    return {};
  }
  bool same = (!was && !now) || (was && now && was.IsNull() && now.IsNull()) ||
              (was && now && was.IsScalar() && now.IsScalar() && SameScalar(was.Scalar(), now.Scalar()));
  if (was && now && was.IsSequence() && now.IsSequence() && was.size() == now.size()) {
    same = true;
    for (size_t i = 0; i < was.size() && same; ++i) same = FirstDifference(was[i], now[i], "", {}).key.empty();
  }
  if (same) return {};
  return {key.empty() ? "(the whole config)" : key, was, now};
}

}  // namespace

void CheckResumedConfig(const std::string& saved_config_path, const ConfigReader& config) {
  const YAML::Node was = LoadPlainYaml(ReadFile(saved_config_path), saved_config_path);
  const YAML::Node now = LoadPlainYaml(config.EffectiveYaml(), config.source());
  const Difference d = FirstDifference(was, now, "", {"train.epochs", "device"});
  if (!d.key.empty())
    throw Error(Cat(saved_config_path, ": ", d.key, " was ", Show(d.was), " and this resume has ", Show(d.now),
                    " (", config.source(), "): a run resumes with the config it started with; only train.epochs "
                    "and device may change"));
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
  std::vector<std::string> versions, fingerprints;
  for (const TrainingDataSource& s : sources) {
    versions.push_back(DatasetGeneratorVersion(s.root));
    fingerprints.push_back(DataFingerprint(s.root));
  }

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
      // Another dataset of the same size and version is still other data; the same data moved is not.
      const std::string fingerprint = recorded.Get<std::string>("fingerprint", "");
      if (fingerprint.empty()) {
        LogWarning(Cat(path, ": ", s.role, " has no fingerprint recorded (a run from before); its content is not "
                       "compared"));
      } else if (fingerprint != fingerprints[i]) {
        throw Error(Cat(path, ": ", s.role, ".fingerprint is '", fingerprint, "' but ", s.root, " is '",
                        fingerprints[i], "'", retrain));
      }
      const std::string root = recorded.Get<std::string>("root");
      if (!fingerprint.empty() && fs::absolute(root).lexically_normal() != fs::absolute(s.root).lexically_normal())
        LogWarning(Cat(path, ": ", s.role, " data moved from ", root, " to ", s.root, " (the same content)"));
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
    out << YAML::Key << "fingerprint" << YAML::Value << fingerprints[i];
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

}  // namespace ddvnb
