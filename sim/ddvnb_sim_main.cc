// ddvnb-sim: airway models, bronchoscope paths, virtual bronchoscopy rendering and datasets.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "core/app.h"
#include "core/config.h"
#include "core/atomic_file.h"
#include "core/frame_preparation.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/input_guard.h"
#include "core/log.h"
#include "core/trajectory_io.h"
#include "core/video_output.h"
#include "sim/airway_generator.h"
#include "sim/airway_import.h"
#include "sim/airway_navigation.h"
#include "sim/body_motion.h"
#include "sim/frame_artefacts.h"
#include "sim/scope_mask.h"
#include "sim/branch_table.h"
#include "sim/camera_path.h"
#include "sim/centerline_accuracy.h"
#include "sim/ct_like_surface.h"
#include "sim/dataset_builder.h"
#include "sim/depth_renderer.h"
#include "sim/mesh_io.h"
#include "sim/sequence_scene.h"
#include "sim/sequence_writer.h"

namespace fs = std::filesystem;

namespace {
// The scanner frame of `ct-surface --ras --offset X,Y,Z` (and of centerline-eval's same flags).
Eigen::Isometry3d ScannerFromModel(bool ras, const std::vector<double>& offset) {
  Eigen::Isometry3d scanner_from_model = Eigen::Isometry3d::Identity();
  if (ras) scanner_from_model.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (!offset.empty()) scanner_from_model.translation() = Eigen::Vector3d(offset[0], offset[1], offset[2]);
  return scanner_from_model;
}
}  // namespace

int main(int argc, char** argv) {
  const int threads = ddvnb::ConfigureThreads();
  CLI::App app("Virtual bronchoscopy simulator: airways, paths, renderers, datasets", "ddvnb-sim");
  app.require_subcommand(1);
  // The version the datasets record (generator_version): scripts compare the two before they reuse a dataset.
  app.set_version_flag("--version", ddvnb::kGeneratorVersion, "Print the generator version datasets record, and exit");

  auto* airway = app.add_subcommand(
      "airway", "Make an airway model (generated, from a branch table, or imported from a CT surface): DIR/airway.ply + DIR/centerline.yaml");
  int64_t airway_seed = 0;
  std::string airway_out, branches, imported_mesh;
  std::vector<double> trachea_point;
  ddvnb::ConfigFlags airway_config;
  auto* seed_flag = airway->add_option("--seed", airway_seed, "Patient seed of the procedural generator");
  auto* branches_flag =
      airway->add_option("--branches", branches, "Branch table CSV (x1,y1,z1,x2,y2,z2,radius[,id,parent,generation])")
          ->check(CLI::ExistingFile);
  auto* mesh_flag = airway
                        ->add_option("--mesh", imported_mesh,
                                     "Import a CT airway surface (STL, OBJ, PLY; mm, any frame): repair it, extract its "
                                     "centreline (also centerline.csv, centerline.png)")
                        ->check(CLI::ExistingFile)
                        ->excludes(seed_flag)
                        ->excludes(branches_flag);
  airway->add_option("--trachea-point", trachea_point, "With --mesh: a point in the trachea, X,Y,Z (mm)")
      ->delimiter(',')
      ->expected(3)
      ->needs(mesh_flag);
  airway->add_option("--out", airway_out, "Output folder")->required();
  ddvnb::AddConfigFlags(airway, &airway_config, /*required=*/false);
  airway->callback([&] {
    const std::vector<const char*> written =
        imported_mesh.empty()
            ? std::vector<const char*>{"airway.ply", "centerline.yaml", "centerline.mrk.json", "config.yaml"}
            : std::vector<const char*>{"airway.ply", "centerline.yaml", "centerline.mrk.json", "centerline.csv",
                                       "centerline.png"};
    for (const char* file : written)
      ddvnb::CheckOutputFile(ddvnb::Cat("--out's ", file), (fs::path(airway_out) / file).string(),
                             {{"--branches", branches}, {"--config", airway_config.path}, {"--mesh", imported_mesh}});
    if (!imported_mesh.empty()) {
      ddvnb::AirwayImportOptions options;
      if (!airway_config.path.empty()) {
        const ddvnb::ConfigReader config = airway_config.Read();
        options.centerline = ddvnb::ReadCenterlineExtractionOptions(config.Section("centerline"));
        config.CheckNoUnknownKeys();
      }
      if (!trachea_point.empty())
        options.centerline.trachea_point_mm = Eigen::Vector3d(trachea_point[0], trachea_point[1], trachea_point[2]);
      ddvnb::LogInfo(ddvnb::ImportAirway(imported_mesh, options, airway_out).summary.BriefReport());
      ddvnb::LogInfo(ddvnb::Cat("wrote ", airway_out,
                                "/airway.ply, centerline.yaml, centerline.mrk.json, centerline.csv and centerline.png"));
      return;
    }
    ddvnb::AirwayGeneratorOptions generator;
    ddvnb::AirwayMesherOptions mesher;
    if (!airway_config.path.empty()) {
      const ddvnb::DatasetOptions options = ddvnb::ReadDatasetOptions(airway_config.Read());
      generator = options.airway;
      mesher = options.mesher;
    }
    const ddvnb::AirwayTree tree = branches.empty() ? ddvnb::GenerateAirwayTree(generator, uint64_t(airway_seed))
                                                    : ddvnb::LoadBranchTable(branches);
    ddvnb::WriteAirway(tree, mesher, airway_out);
    if (!airway_config.path.empty()) airway_config.Read().SaveEffective((fs::path(airway_out) / "config.yaml").string());
    ddvnb::LogInfo(ddvnb::Cat("wrote ", airway_out, "/airway.ply, centerline.yaml and centerline.mrk.json (", tree.branches.size(),
                              " branches, ", tree.MaxGeneration(), " generations)"));
  });

  auto* ct_surface = app.add_subcommand(
      "ct-surface", "An airway's surface as a CT segmentation gives it (voxelised, noisy, smoothed, cut open), as STL");
  std::string ct_airway, ct_out;
  int64_t ct_seed = 0;
  bool ct_ras = false;
  std::vector<double> ct_offset;
  ddvnb::CtLikeSurfaceOptions ct_options;
  ct_surface->add_option("--airway", ct_airway, "Airway folder (airway.ply, centerline.yaml)")
      ->required()
      ->check(CLI::ExistingDirectory);
  ct_surface->add_option("--out", ct_out, "Output STL")->required();
  ct_surface->add_option("--seed", ct_seed, "Noise seed");
  ct_surface->add_option("--voxel", ct_options.voxel_mm, "The scan's voxel (mm)");
  ct_surface->add_flag("--ras", ct_ras, "Turn the model's LPS axes into RAS (180 deg about z)");
  ct_surface->add_option("--offset", ct_offset, "Then move it by X,Y,Z (mm), into a scanner's frame")
      ->delimiter(',')
      ->expected(3);
  ct_surface->callback([&] {
    const std::string mesh_file = (fs::path(ct_airway) / "airway.ply").string(),
                      centerline_file = (fs::path(ct_airway) / "centerline.yaml").string();
    ddvnb::CheckOutputFile("--out", ct_out, {{"--airway's airway.ply", mesh_file}});
    const ddvnb::AirwayTree tree = ddvnb::LoadCenterline(centerline_file);
    ct_options.scanner_from_model = ScannerFromModel(ct_ras, ct_offset);
    const ddvnb::TriangleMesh surface =
        ddvnb::CtLikeSurface(ddvnb::LoadMesh(mesh_file), tree.branches[0].start_mm, tree.branches[0].Direction(),
                             ct_options, uint64_t(ct_seed));
    ddvnb::SaveStl(surface, ct_out);
    ddvnb::LogInfo(ddvnb::Cat("wrote ", ct_out, " (", surface.faces.size(), " faces)"));
  });

  auto* centerline_eval = app.add_subcommand(
      "centerline-eval", "An extracted centreline against a true one (of the airway a ct-surface came from)");
  std::string truth_file, est_file;
  bool eval_ras = false;
  std::vector<double> eval_offset;
  centerline_eval->add_option("--truth", truth_file, "True centerline.yaml (the model's frame)")
      ->required()
      ->check(CLI::ExistingFile);
  centerline_eval->add_option("--est", est_file, "Extracted centerline.yaml")->required()->check(CLI::ExistingFile);
  centerline_eval->add_flag("--ras", eval_ras, "The extraction's frame is the model's turned into RAS (as ct-surface --ras)");
  centerline_eval->add_option("--offset", eval_offset, "and moved by X,Y,Z (mm), as ct-surface --offset")
      ->delimiter(',')
      ->expected(3);
  centerline_eval->callback([&] {
    std::cout << ddvnb::CompareCenterlines(ddvnb::LoadCenterline(truth_file), ddvnb::LoadCenterline(est_file),
                                           ScannerFromModel(eval_ras, eval_offset))
                     .BriefReport()
              << "\n";
  });

  auto* path = app.add_subcommand("path", "Plan a bronchoscope trajectory along the centreline (TUM)");
  std::string path_airway, path_out;
  int64_t path_seed = 0;
  ddvnb::PathOptions path_options;
  ddvnb::ConfigFlags path_config;
  path->add_option("--airway", path_airway, "Airway folder (centerline.yaml)")->required()->check(CLI::ExistingDirectory);
  path->add_option("--out", path_out, "Output TUM file")->required();
  path->add_option("--seed", path_seed, "Random seed");
  ddvnb::AddConfigFlags(path, &path_config, /*required=*/false);
  auto* frames_flag =
      path->add_option("--frames", path_options.frames, "Only the first N poses (default: the whole procedure)");
  auto* fps_flag = path->add_option("--fps", path_options.fps, "Frame rate");
  auto* target_flag = path->add_option("--target", path_options.target_branch, "Target branch id (default: random)");
  std::vector<double> target_point;
  path->add_option("--target-point", target_point, "Target: the branch nearest to X,Y,Z (mm)")
      ->delimiter(',')
      ->expected(3)
      ->excludes(target_flag);
  int start_count = 0;
  std::vector<double> start_range_mm;
  auto* starts_flag =
      path->add_option("--starts", start_count, "Instead of a procedure: N first poses of procedures that begin "
                                                "anywhere in the upper trachea, each its own (ddvnb-infer start-eval)")
          ->check(CLI::Range(1, ddvnb::kMaxPathFrames))
          ->excludes(frames_flag)
          ->excludes(target_flag)
          ->excludes("--target-point");
  path->add_option("--start-range-mm", start_range_mm, "With --starts: from A to B mm below the trachea's entry "
                                                       "(default: 5 mm to half the trachea)")
      ->delimiter(',')
      ->expected(2)
      ->needs(starts_flag);
  path->callback([&] {
    ddvnb::PathOptions options = path_options;
    if (!path_config.path.empty()) {
      options = ddvnb::ReadDatasetOptions(path_config.Read()).path;
      if (*frames_flag) options.frames = path_options.frames;
      if (*fps_flag) options.fps = path_options.fps;
      if (*target_flag) options.target_branch = path_options.target_branch;
    }
    const std::string centerline_file = (fs::path(path_airway) / "centerline.yaml").string();
    ddvnb::CheckOutputFile("--out", path_out,
                           {{"--airway's centerline.yaml", centerline_file}, {"--config", path_config.path}});
    const ddvnb::AirwayTree tree = ddvnb::LoadCenterline(centerline_file);
    if (!target_point.empty())
      options.target_branch = ddvnb::Locate(tree, Eigen::Vector3d(target_point[0], target_point[1], target_point[2])).branch;
    if (start_count > 0) {
      const double trachea_mm = tree.branches.front().Length();
      const double from_mm = start_range_mm.empty() ? 5 : start_range_mm[0];
      const double to_mm = start_range_mm.empty() ? trachea_mm / 2 : start_range_mm[1];
      const ddvnb::Trajectory starts =
          ddvnb::PlanStarts(tree, options, start_count, from_mm, to_mm, uint64_t(path_seed));
      const std::string report =
          ddvnb::Cat("path: ", start_count, " starts, ", from_mm, "-", to_mm, " mm below the trachea's entry (",
                     trachea_mm, " mm long), seed ", path_seed);
      ddvnb::WriteTumTrajectory(path_out, starts, report);
      ddvnb::LogInfo(report);
      return;
    }
    ddvnb::PathSummary summary;
    const ddvnb::Trajectory poses = ddvnb::PlanPath(tree, options, uint64_t(path_seed), &summary);
    ddvnb::WriteTumTrajectory(path_out, poses, summary.BriefReport());
    ddvnb::LogInfo(summary.BriefReport());
  });

  auto* render = app.add_subcommand("render", "Render depth (and RGB) at each pose of a trajectory");
  std::string mesh, poses, camera, render_out, style = "patient", backend = "raycast", centerline;
  bool rgb = false;
  int64_t render_seed = 0;
  render->add_option("--mesh", mesh, "Airway mesh (STL, OBJ, PLY; world mm)")->required()->check(CLI::ExistingFile);
  render->add_option("--poses", poses, "TUM trajectory")->required()->check(CLI::ExistingFile);
  render->add_option("--camera", camera, "Camera YAML")->required()->check(CLI::ExistingFile);
  render->add_option("--out", render_out, "Output sequence folder")->required();
  render->add_flag("--rgb", rgb, "Also render realistic frames");
  render->add_option("--style", style, "Frame style")->check(CLI::IsMember({"phantom", "patient"}));
  render->add_option("--seed", render_seed, "Appearance (material) and static deformation seed");
  render->add_option("--backend", backend, "Renderer")->check(CLI::IsMember({"raycast", "osmesa"}));
  render->add_option("--centerline", centerline,
                     "centerline.yaml for cartilage rings and the body's axes (default: beside the mesh, if there)");
  ddvnb::RendererOptions renderer_options;
  bool flat_normals = false;
  render->add_flag("--flat-normals", flat_normals,
                   "Shade with each face's own normal (the mesh's facets show); default: the vertex normals interpolated");
  ddvnb::BodyMotionOptions body_motion;
  render->add_option("--static-rms", body_motion.static_rms_mm,
                     "CT-to-body mismatch: RMS (mm) of a static smooth deformation of the airway (drawn from --seed)")
      ->check(ddvnb::FiniteRange(0, 50));
  render->add_option("--static-wavelength", body_motion.static_wavelength_mm, "Its wavelength (mm)")
      ->check(ddvnb::FiniteRange(5, 1e4));
  render->add_option("--breathing", body_motion.breathing_mm,
                     "Breathing: peak displacement (mm) at the tree's lowest point, mostly cranio-caudal")
      ->check(ddvnb::FiniteRange(0, 50));
  render->add_option("--breathing-trachea", body_motion.breathing_trachea_mm, "... and in the trachea (mm)")
      ->check(ddvnb::FiniteRange(0, 50));
  render->add_option("--breathing-period", body_motion.breathing_period_s, "Breathing period (s)")
      ->check(ddvnb::FiniteRange(0.1, 1e3));
  render->add_option("--breathing-lateral", body_motion.breathing_lateral,
                     "Lateral expansion at the widest point, as a fraction of the cranio-caudal amplitude")
      ->check(ddvnb::FiniteRange(0, 1));
  bool typical_artefacts = false;
  ddvnb::ArtefactOptions artefact_rates;
  render->add_flag("--artefacts", typical_artefacts,
                   "Real frames' artefacts at typical rates (motion blur, blown highlights, bubbles and mucus, "
                   "exposure jumps, near-black frames; the flags below set each)");
  std::vector<CLI::Option*> artefact_options;  // one per ArtefactOptions field, in its order
  for (const auto& [field, member] : ddvnb::ArtefactOptions::Fields()) {
    std::string flag = std::string("--") + field;
    std::replace(flag.begin(), flag.end(), '_', '-');
    artefact_options.push_back(
        render->add_option(flag, artefact_rates.*member, "An artefact's rate (with --rgb; see sim/frame_artefacts.h)")
            ->check(ddvnb::FiniteRange(0, 1)));
  }
  ddvnb::ScopeMaskOptions scope_mask;
  render->add_option("--scope-mask", scope_mask.shape,
                     "The scope's image area, black beyond its rim: none, round or octagon (default: the camera's own "
                     "mask, if its YAML names one; else none)")
      ->check(CLI::IsMember({"none", "round", "octagon"}));
  render->add_option("--scope-mask-radius", scope_mask.radius,
                     "The rim's distance from the principal point over half the frame's shorter side (1: touching the edges)")
      ->check(ddvnb::FiniteRange(0.01, 2));
  render->callback([&] {
    const std::string rings_file =
        !centerline.empty() ? centerline : (fs::path(mesh).parent_path() / "centerline.yaml").string();
    ddvnb::CheckOutputFolder("--out", render_out,
                             {{"--mesh", mesh}, {"--poses", poses}, {"--camera", camera}, {"--centerline", rings_file}});
    const ddvnb::Camera cam = ddvnb::LoadCamera(camera);
    const ddvnb::Trajectory trajectory = ddvnb::ReadTumTrajectory(poses);
    if (trajectory.empty()) throw ddvnb::Error(ddvnb::Cat(poses, ": no poses"));
    body_motion.seed = uint64_t(render_seed);
    body_motion.Check("ddvnb-sim render");
    if (body_motion.Active() && !fs::exists(rings_file))
      throw ddvnb::Error(ddvnb::Cat(rings_file, ": missing (--static-rms and --breathing need the airway's centreline; "
                                                "--centerline names it)"));
    // --artefacts gives the typical rates; a rate's own flag sets it, on or off.
    ddvnb::ArtefactOptions artefacts = typical_artefacts ? ddvnb::ArtefactOptions::Typical() : ddvnb::ArtefactOptions();
    for (size_t k = 0; k < artefact_options.size(); ++k)
      if (artefact_options[k]->count() > 0) {
        const auto member = ddvnb::ArtefactOptions::Fields()[k].second;
        artefacts.*member = artefact_rates.*member;
      }
    if (artefacts.Active() && !rgb) throw ddvnb::Error("render: --artefacts and the artefact rates need --rgb");
    const ddvnb::TriangleMesh airway_mesh = ddvnb::LoadMesh(mesh);
    std::vector<ddvnb::RingedSegment> rings;
    ddvnb::AirwayTree tree;
    if (fs::exists(rings_file)) {
      tree = ddvnb::LoadCenterline(rings_file);
      rings = ddvnb::RingedSegments(tree);
    }
    renderer_options.smooth_normals = !flat_normals;
    const std::unique_ptr<ddvnb::SequenceScene> scene =
        ddvnb::SequenceScene::Make(airway_mesh, tree, body_motion, backend, renderer_options);
    const ddvnb::Material material = ddvnb::DrawMaterial(style, uint64_t(render_seed));
    ddvnb::SequenceOptions options;
    options.rgb = rgb;
    options.material = &material;
    options.rings = &rings;
    options.noise_seed = uint64_t(render_seed);
    options.artefacts = artefacts;
    if (scope_mask.Active() && !cam.mask_path.empty())
      throw ddvnb::Error(ddvnb::Cat("render: --scope-mask: ", camera, " names its own mask (", cam.mask_path, ")"));
    options.scope_mask =
        scope_mask.Active() ? ddvnb::DrawScopeMask(cam, scope_mask) : ddvnb::ReadScopeMask(cam, camera);
    options.threads = threads;
    options.name = fs::path(render_out).filename().string();
    ddvnb::WriteFolderAtomically(render_out, "ddvnb-sim render", [&](const std::string& folder) {
      ddvnb::LogInfo(ddvnb::WriteSequence(*scene, cam, trajectory, folder, options).BriefReport());
    });
  });

  auto* video = app.add_subcommand("video", "Write a folder of frames (a sequence's rgb/) as a video, as a "
                                              "bronchoscope's video processor records it");
  std::string video_frames, video_out;
  ddvnb::VideoOutputOptions video_options;
  video->add_option("--frames", video_frames, "Folder of frames (000000.png, ...)")
      ->required()
      ->check(CLI::ExistingDirectory);
  video->add_option("--out", video_out, "Output video (.mp4, .avi, .mkv, ...)")->required();
  video->add_option("--codec", video_options.codec,
                    "mp4v (MPEG-4 part 2), avc1 (H.264), MJPG (frame by frame) or FFV1 (lossless)");
  video->add_option("--fps", video_options.fps, "Frame rate")->check(ddvnb::FiniteRange(0.001, 1000));
  video->callback([&] {
    ddvnb::WriteVideo(ddvnb::ListFrames(video_frames), video_out, video_options);
    ddvnb::LogInfo(ddvnb::Cat("wrote ", video_out));
  });

  auto* dataset = app.add_subcommand("dataset", "Write cases x sequences of rendered data");
  std::string dataset_out, shard;
  std::vector<std::string> merge;
  ddvnb::ConfigFlags dataset_config;
  ddvnb::AddConfigFlags(dataset, &dataset_config, false);
  dataset->add_option("--shard", shard,
                      "I/N: write only the cases c with c % N == I (N jobs write disjoint shards of one dataset)");
  auto* merge_flag = dataset->add_option("--merge", merge,
                                         "Shard folders (--shard I/N of one config) to merge into --out")
                         ->excludes("--config")
                         ->excludes("--shard");
  bool print_config = false;
  auto* out_flag = dataset->add_option("--out", dataset_out, "Dataset root folder (required unless --print-config)");
  // Scripts compare it with a dataset's config.yaml to tell whether the dataset is of these arguments.
  dataset->add_flag("--print-config", print_config,
                    "Print the config.yaml this dataset would record (the --config file with every --set), and exit")
      ->excludes(out_flag);
  dataset->callback([&] {
    if (*merge_flag) {
      if (dataset_out.empty()) throw ddvnb::Error("dataset --merge: --out is required");
      std::vector<ddvnb::CommandInput> inputs;
      for (const std::string& dir : merge) inputs.push_back({"--merge", dir});
      ddvnb::CheckOutputFolder("--out", dataset_out, inputs);
      ddvnb::LogInfo(ddvnb::MergeDatasetShards(merge, dataset_out).BriefReport());
      return;
    }
    if (dataset_config.path.empty()) throw ddvnb::Error("dataset: --config is required (or --merge)");
    const ddvnb::ConfigReader config = dataset_config.Read();
    ddvnb::DatasetOptions options = ddvnb::ReadDatasetOptions(config);
    if (!shard.empty()) std::tie(options.shard_index, options.shard_count) = ddvnb::ParseShard(shard, "--shard");
    if (print_config) {
      std::cout << config.EffectiveYaml();
      return;
    }
    if (dataset_out.empty()) throw ddvnb::Error("dataset: --out is required (or --print-config)");
    ddvnb::CheckOutputFolder("--out", dataset_out, {{"--config", dataset_config.path}});
    ddvnb::LogInfo(ddvnb::BuildDataset(options, dataset_out, config.EffectiveYaml(), threads).BriefReport());
  });

  return ddvnb::RunApp(app, argc, argv);
}
