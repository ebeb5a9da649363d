#include "sim/dataset_builder.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/error.h"
#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "core/log.h"
#include "sim/depth_renderer.h"
#include "sim/frame_shader.h"
#include "sim/mesh_io.h"
#include "sim/sequence_scene.h"
#include "sim/sequence_writer.h"

namespace ddvnb {
namespace fs = std::filesystem;

namespace {
uint64_t Mix(uint64_t a, uint64_t b) {
  uint64_t x = a ^ (b + 0x9e3779b97f4a7c15ull + (a << 6) + (a >> 2));
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::string IndexedName(const char* prefix, int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%s_%03d", prefix, index);
  return name;
}
}  // namespace

uint64_t CaseSeed(uint64_t dataset_seed, int case_index) { return Mix(dataset_seed, uint64_t(case_index) + 1); }
uint64_t SequenceSeed(uint64_t case_seed, int sequence_index) { return Mix(case_seed, uint64_t(sequence_index) + 1001); }

void DatasetOptions::Check(const std::string& context) const {
  CheckOption(cases >= 1, context, "dataset.cases", "must be >= 1", cases);
  CheckOption(sequences_per_case >= 1, context, "dataset.sequences_per_case", "must be >= 1", sequences_per_case);
  CheckOption(first_sequence >= 0, context, "dataset.first_sequence", "must be >= 0", first_sequence);
  CheckOption(style == "patient" || style == "phantom", context, "dataset.style", "must be patient or phantom", style);
  CheckOption(rgb || depth, context, "dataset.rgb", "or dataset.depth must be true", rgb);
  CheckOption(intrinsics_jitter >= 0 && intrinsics_jitter < 0.5, context, "dataset.intrinsics_jitter",
              "must be in [0, 0.5)", intrinsics_jitter);
  CheckOption(backend == "raycast" || backend == "osmesa", context, "dataset.backend", "must be raycast or osmesa",
              backend);
  CheckOption(shard_count >= 1 && shard_index >= 0 && shard_index < shard_count, context, "--shard",
              "must be I/N with 0 <= I < N", Cat(shard_index, "/", shard_count));
  camera.Check(context + " (camera)");
  airway.Check(context + " (airway)");
  mesher.Check(context + " (mesher)");
  path.Check(context + " (path)");
  mismatch.Check(context + " (mismatch)");
  artefacts.Check(context + " (artefacts)");
  CheckOption(!artefacts.Active() || rgb, context, "dataset.rgb", "must be true with artefacts", rgb);
  scope_mask.Check(context);
  CheckOption(!scope_mask.Active() || camera_mask.empty(), context, "scope_mask.shape",
              "must be none when the camera names its own mask", scope_mask.shape);
  CheckOption(camera_mask.empty() || (camera_mask.cols == camera.width && camera_mask.rows == camera.height), context,
              "dataset.camera", "names a mask of another size than the camera", Cat(camera_mask.cols, "x", camera_mask.rows));
  CheckOption(!mismatch.Breathing() || backend == "raycast", context, "dataset.backend",
              "must be raycast with mismatch.breathing_mm (breathing refits the BVH each frame)", backend);
}

DatasetOptions ReadDatasetOptions(const ConfigReader& config) {
  DatasetOptions o;
  const ConfigReader dataset = config.Section("dataset");
  const fs::path config_dir = fs::path(config.source()).parent_path();
  for (const std::string& airway : dataset.Get<std::vector<std::string>>("airways", {})) {
    const fs::path path(airway);
    o.airways.push_back((path.is_absolute() ? path : config_dir / path).string());
    if (!fs::exists(o.airways.back()))
      throw Error(Cat(config.source(), ": dataset.airways: no such folder or mesh: ", o.airways.back()));
  }
  o.cases = o.airways.empty() ? dataset.Get<int>("cases") : dataset.Get<int>("cases", int(o.airways.size()));
  if (!o.airways.empty() && o.cases != int(o.airways.size()))
    throw Error(Cat(config.source(), ": dataset.cases is ", o.cases, " but dataset.airways names ", o.airways.size()));
  o.sequences_per_case = dataset.Get<int>("sequences_per_case");
  o.first_sequence = dataset.Get<int>("first_sequence", o.first_sequence);
  o.seed = static_cast<uint64_t>(dataset.Get<int64_t>("seed"));
  o.style = dataset.Get<std::string>("style", o.style);
  o.rgb = dataset.Get<bool>("rgb", o.rgb);
  o.depth = dataset.Get<bool>("depth", o.depth);
  const fs::path camera_path(dataset.Get<std::string>("camera"));
  const std::string camera_file = (camera_path.is_absolute() ? camera_path : config_dir / camera_path).string();
  o.camera = LoadCamera(camera_file);
  o.camera_mask = ReadScopeMask(o.camera, camera_file);  // the scope's own, taken to the dataset's frames as the camera
  o.camera.mask_path.clear();
  if (dataset.Has("image_size")) {
    const int size = dataset.Get<int>("image_size");
    CheckOption(size >= 8 && size <= 4096, config.source(), "dataset.image_size", "must be in [8, 4096]", size);
    o.camera = o.camera.CenterSquare(size);
    if (!o.camera_mask.empty()) o.camera_mask = CenterSquareResize(o.camera_mask, size, cv::INTER_NEAREST);
  }
  o.intrinsics_jitter = dataset.Get<double>("intrinsics_jitter", o.intrinsics_jitter);
  o.backend = dataset.Get<std::string>("backend", o.backend);
  o.smooth_normals = dataset.Get<bool>("smooth_normals", o.smooth_normals);
  if (config.Has("airway")) o.airway = ReadAirwayGeneratorOptions(config.Section("airway"));
  if (config.Has("mesher")) o.mesher = ReadAirwayMesherOptions(config.Section("mesher"));
  if (config.Has("path")) o.path = ReadPathOptions(config.Section("path"));
  if (config.Has("centerline")) o.import.centerline = ReadCenterlineExtractionOptions(config.Section("centerline"));
  o.mismatch = ReadBodyMotionOptions(config, "mismatch");
  o.artefacts = ReadArtefactOptions(config, "artefacts");
  o.scope_mask = ReadScopeMaskOptions(config, "scope_mask");
  config.CheckNoUnknownKeys();
  o.Check(config.source());
  return o;
}

TriangleMesh WriteAirway(const AirwayTree& tree, const AirwayMesherOptions& options, const std::string& dir) {
  AirwayMesherSummary summary;
  TriangleMesh mesh = MeshAirway(tree, options, &summary);
  LogInfo(summary.BriefReport());
  SaveAirwayFolder(tree, mesh, dir);
  return mesh;
}

std::string DatasetSummary::BriefReport() const {
  return Cat("dataset: ", cases, " cases, ", sequences, " sequences, ", frames, " frames in ", seconds, " s (",
             seconds > 0 ? frames / seconds : 0.0, " frames/s)");
}

namespace {

// Case c's airway, written into its folder: grown from its seed, copied from a folder `ddvnb-sim airway` wrote, or
// imported from a CT surface.
std::pair<AirwayTree, TriangleMesh> CaseAirway(const DatasetOptions& options, int c, uint64_t case_seed,
                                              const std::string& case_dir) {
  if (options.airways.empty()) {
    LogInfo(Cat(IndexedName("case", c), ": growing and meshing the airway"));
    const AirwayTree tree = GenerateAirwayTree(options.airway, case_seed);
    return {tree, WriteAirway(tree, options.mesher, case_dir)};
  }
  const fs::path source(options.airways[c]), dir(case_dir);
  fs::create_directories(dir);
  if (fs::is_directory(source)) {
    LogInfo(Cat(IndexedName("case", c), ": the airway of ", source.string()));
    const AirwayTree tree = LoadCenterline((source / "centerline.yaml").string());
    const TriangleMesh mesh = LoadMesh((source / "airway.ply").string());
    SaveAirwayFolder(tree, mesh, dir.string());
    return {tree, mesh};
  }
  LogInfo(Cat(IndexedName("case", c), ": importing ", source.string()));
  ImportedAirway imported = ImportAirway(source.string(), options.import, case_dir);
  LogInfo(imported.summary.BriefReport());
  return {std::move(imported.tree), std::move(imported.surface)};
}

std::string DatasetYaml(const YAML::Node& meta) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << meta;
  return std::string(out.c_str()) + "\n";
}

template <typename Options>
void RecordFields(const ConfigFields<Options>& fields, const Options& options, YAML::Node node) {
  for (const auto& [key, member] : fields) node[key] = options.*member;
}

// BuildDataset into `root`, a fresh folder.
DatasetSummary WriteDataset(const DatasetOptions& options, const std::string& root, const std::string& effective_yaml,
                            int threads) {
  const auto start = std::chrono::steady_clock::now();
  DatasetSummary summary;
  YAML::Node cases_node(YAML::NodeType::Sequence);
  for (int c = 0; c < options.cases; ++c) {
    if (c % options.shard_count != options.shard_index) continue;  // another shard's
    const uint64_t case_seed = CaseSeed(options.seed, c);
    const std::string case_name = IndexedName("case", c);
    const fs::path case_dir = fs::path(root) / case_name;
    const auto [tree, mesh] = CaseAirway(options, c, case_seed, case_dir.string());
    // The frames' airway: the case's model itself, or its body (one deformation per case: one CT, one patient).
    RendererOptions renderer_options;
    renderer_options.smooth_normals = options.smooth_normals;
    BodyMotionOptions mismatch = options.mismatch;
    mismatch.seed = case_seed ^ 0x9E3779B97F4A7C15ull;  // not the material's stream
    const std::unique_ptr<SequenceScene> scene =
        SequenceScene::Make(mesh, tree, mismatch, options.backend, renderer_options);
    const Material material = DrawMaterial(options.style, case_seed);
    const std::vector<RingedSegment> rings = RingedSegments(tree);
    YAML::Node case_node;
    case_node["name"] = case_name;
    case_node["seed"] = case_seed;
    if (!options.airways.empty()) case_node["airway"] = options.airways[c];
    case_node["branches"] = tree.branches.size();
    case_node["faces"] = mesh.faces.size();
    for (int s = options.first_sequence; s < options.first_sequence + options.sequences_per_case; ++s) {
      const uint64_t sequence_seed = SequenceSeed(case_seed, s);
      const std::string sequence_name = IndexedName("seq", s);
      PathSummary path_summary;
      const Trajectory poses = PlanPath(tree, options.path, sequence_seed, &path_summary);
      Camera camera = options.camera;
      std::mt19937_64 rng(sequence_seed);
      const double focal_scale =
          1 + std::uniform_real_distribution<double>(-options.intrinsics_jitter, options.intrinsics_jitter)(rng);
      camera.fx *= focal_scale;
      camera.fy *= focal_scale;
      camera.undistorted_fx *= focal_scale;  // the frames' pinhole varies alike (0 stays the lens's own)
      camera.undistorted_fy *= focal_scale;
      SequenceOptions sequence_options;
      sequence_options.depth = options.depth;
      sequence_options.rgb = options.rgb;
      sequence_options.material = &material;
      sequence_options.rings = &rings;
      sequence_options.noise_seed = sequence_seed;
      sequence_options.artefacts = options.artefacts;
      sequence_options.scope_mask =
          options.scope_mask.Active() ? DrawScopeMask(camera, options.scope_mask) : options.camera_mask;
      sequence_options.threads = threads;
      const SequenceSummary written =
          WriteSequence(*scene, camera, poses, (case_dir / sequence_name).string(), sequence_options);
      LogInfo(Cat(case_name, "/", sequence_name, ": ", path_summary.BriefReport(), "; ", written.BriefReport()));
      YAML::Node sequence_node;
      sequence_node["name"] = sequence_name;
      sequence_node["seed"] = sequence_seed;
      for (const std::vector<int>& route : path_summary.routes) sequence_node["targets"].push_back(route.back());
      sequence_node["frames"] = written.frames;
      sequence_node["fx"] = camera.fx;
      case_node["sequences"].push_back(sequence_node);
      ++summary.sequences;
      summary.frames += written.frames;
    }
    cases_node.push_back(case_node);
    ++summary.cases;
  }
  YAML::Node meta;
  meta["generator_version"] = kGeneratorVersion;
  meta["domain"] = options.rgb ? (options.depth ? "real-style frames (X) + virtual depth and poses (Z)"
                                                : "real-style frames (X)")
                               : "virtual depth and poses (Z)";
  meta["style"] = options.style;
  meta["seed"] = options.seed;
  meta["width"] = options.camera.width;
  meta["height"] = options.camera.height;
  const Camera& k = options.camera;
  YAML::Node intrinsics(YAML::NodeType::Sequence);
  for (double value : {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}) intrinsics.push_back(value);
  intrinsics.SetStyle(YAML::EmitterStyle::Flow);
  meta["K"] = intrinsics;
  meta["intrinsics_jitter"] = options.intrinsics_jitter;
  if (!options.smooth_normals) meta["smooth_normals"] = false;
  meta["depth_scale"] = kDepthScale;
  meta["z_max"] = options.camera.far_mm;
  meta["fps"] = options.path.fps;
  if (options.artefacts.Active()) RecordFields(ArtefactOptions::Fields(), options.artefacts, meta["artefacts"]);
  if (options.mismatch.Active()) RecordFields(BodyMotionOptions::Fields(), options.mismatch, meta["mismatch"]);
  if (options.scope_mask.Active()) {
    meta["scope_mask"]["shape"] = options.scope_mask.shape;
    meta["scope_mask"]["radius"] = options.scope_mask.radius;
  }
  meta["cases"] = cases_node;
  if (options.shard_count > 1) {  // last: the merge takes it out and leaves the rest as the whole dataset has it
    meta["shard"]["index"] = options.shard_index;
    meta["shard"]["count"] = options.shard_count;
    meta["shard"]["cases"] = options.cases;
  }
  WriteFileAtomically((fs::path(root) / "config.yaml").string(), effective_yaml);
  WriteFileAtomically((fs::path(root) / "dataset.yaml").string(), DatasetYaml(meta));
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace

DatasetSummary BuildDataset(const DatasetOptions& options, const std::string& root, const std::string& effective_yaml,
                            int threads) {
  options.Check();
  DatasetSummary summary;
  WriteFolderAtomically(root, "ddvnb-sim dataset", [&](const std::string& folder) {
    summary = WriteDataset(options, folder, effective_yaml, threads);
  });
  return summary;
}

std::pair<int, int> ParseShard(const std::string& text, const std::string& flag) {
  int index = -1, count = 0;
  char end = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &index, &count, &end) != 2 || count < 1 || index < 0 || index >= count)
    throw Error(Cat(flag, " must be I/N with 0 <= I < N (got '", text, "')"));
  return {index, count};
}

namespace {

struct Shard {
  std::string dir;
  YAML::Node meta;
  std::string config;
  int index = 0, count = 0, cases = 0;
};

Shard ReadShard(const std::string& dir) {
  Shard shard;
  shard.dir = dir;
  const std::string yaml = (fs::path(dir) / "dataset.yaml").string();
  try {
    shard.meta = YAML::Load(ReadFile(yaml));
  } catch (const YAML::Exception& e) {
    throw Error(Cat(yaml, ": ", e.what()));
  }
  shard.config = ReadFile((fs::path(dir) / "config.yaml").string());
  const YAML::Node info = shard.meta["shard"];
  if (!info || !info["index"] || !info["count"] || !info["cases"])
    throw Error(Cat(yaml, ": not a shard (no shard: index, count, cases; write it with ddvnb-sim dataset --shard I/N)"));
  try {
    shard.index = info["index"].as<int>();
    shard.count = info["count"].as<int>();
    shard.cases = info["cases"].as<int>();
  } catch (const YAML::Exception&) {
    throw Error(Cat(yaml, ": shard: index, count and cases must be integers"));
  }
  if (!shard.meta["cases"].IsSequence() && !shard.meta["cases"].IsNull())
    throw Error(Cat(yaml, ": cases must be a list"));
  return shard;
}

// The dataset's description without its cases and shard: what every shard of one dataset has alike.
std::string Common(YAML::Node meta) {
  YAML::Node copy = YAML::Clone(meta);
  copy.remove("cases");
  copy.remove("shard");
  return DatasetYaml(copy);
}

}  // namespace

DatasetSummary MergeDatasetShards(const std::vector<std::string>& shard_dirs, const std::string& root) {
  const auto start = std::chrono::steady_clock::now();
  if (shard_dirs.empty()) throw Error("--merge: no shard folders");
  std::vector<Shard> shards;
  for (const std::string& dir : shard_dirs) shards.push_back(ReadShard(dir));
  const Shard& first = shards.front();
  std::vector<const Shard*> by_index(first.count, nullptr);
  std::map<std::string, std::pair<const Shard*, YAML::Node>> cases;  // by name
  for (const Shard& shard : shards) {
    const std::string what = (fs::path(shard.dir) / "dataset.yaml").string();
    if (shard.config != first.config)
      throw Error(Cat(shard.dir, "/config.yaml differs from ", first.dir, "/config.yaml: a shard of another config"));
    if (shard.meta["generator_version"].as<std::string>("") != first.meta["generator_version"].as<std::string>(""))
      throw Error(Cat(what, ": generator_version '", shard.meta["generator_version"].as<std::string>(""), "' but ",
                      first.dir, " has '", first.meta["generator_version"].as<std::string>(""), "'"));
    if (shard.count != first.count || shard.cases != first.cases)
      throw Error(Cat(what, ": shard ", shard.index, " of ", shard.count, " (", shard.cases, " cases) but ", first.dir,
                      " is of ", first.count, " (", first.cases, " cases)"));
    if (shard.index < 0 || shard.index >= shard.count) throw Error(Cat(what, ": shard index ", shard.index, " of ", shard.count));
    if (by_index[shard.index])
      throw Error(Cat(what, ": shard ", shard.index, " of ", shard.count, " again (", by_index[shard.index]->dir, ")"));
    by_index[shard.index] = &shard;
    if (Common(shard.meta) != Common(first.meta))
      throw Error(Cat(what, ": describes another dataset than ", first.dir, "/dataset.yaml"));
    for (const YAML::Node& c : shard.meta["cases"]) {
      const std::string name = c["name"].as<std::string>("");
      if (name.empty() || !fs::is_directory(fs::path(shard.dir) / name))
        throw Error(Cat(what, ": case '", name, "' has no folder in ", shard.dir));
      if (!cases.emplace(name, std::make_pair(&shard, c)).second)
        throw Error(Cat(what, ": case ", name, " is in another shard too (", cases[name].first->dir, ")"));
    }
  }
  for (int i = 0; i < first.count; ++i)
    if (!by_index[i]) throw Error(Cat("--merge: shard ", i, "/", first.count, " is missing (", shards.size(), " given)"));
  std::vector<std::string> names;  // in the order of the whole dataset
  for (int c = 0; c < first.cases; ++c) {
    names.push_back(IndexedName("case", c));
    if (!cases.count(names.back()))
      throw Error(Cat("--merge: ", names.back(), " is in no shard (a shard written with another config?)"));
  }
  if (static_cast<int>(cases.size()) != first.cases)
    throw Error(Cat("--merge: ", cases.size(), " cases in the shards but the dataset has ", first.cases));

  DatasetSummary summary;
  YAML::Node merged = YAML::Clone(first.meta);
  merged.remove("shard");
  YAML::Node merged_cases(YAML::NodeType::Sequence);
  for (const std::string& name : names) {
    const auto& from = cases.at(name);
    merged_cases.push_back(from.second);
    ++summary.cases;
    for (const YAML::Node& sequence : from.second["sequences"]) {
      ++summary.sequences;
      summary.frames += sequence["frames"].as<int>(0);
    }
  }
  merged["cases"] = merged_cases;
  WriteFolderAtomically(root, "ddvnb-sim dataset", [&](const std::string& folder) {
    for (const std::string& name : names)
      fs::copy(fs::path(cases.at(name).first->dir) / name, fs::path(folder) / name, fs::copy_options::recursive);
    WriteFileAtomically((fs::path(folder) / "config.yaml").string(), first.config);
    WriteFileAtomically((fs::path(folder) / "dataset.yaml").string(), DatasetYaml(merged));
  });
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ddvnb
