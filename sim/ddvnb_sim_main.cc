// ddvnb-sim: airway models, bronchoscope paths, virtual bronchoscopy rendering and datasets.
#include <CLI/CLI.hpp>

#include "core/app.h"

int main(int argc, char** argv) {
  ddvnb::ConfigureThreads();
  CLI::App app("Virtual bronchoscopy simulator: airways, paths, renderers, datasets", "ddvnb-sim");
  app.require_subcommand(1);

  auto* airway = app.add_subcommand("airway", "Make an airway model: DIR/airway.ply + DIR/centerline.yaml");
  int airway_seed = 0;
  std::string airway_out, branches;
  ddvnb::ConfigFlags airway_config;
  airway->add_option("--seed", airway_seed, "Patient seed of the procedural generator");
  airway->add_option("--branches", branches, "Branch table CSV (x1,y1,z1,x2,y2,z2,radius[,id,parent,generation])")
      ->check(CLI::ExistingFile);
  airway->add_option("--out", airway_out, "Output folder")->required();
  ddvnb::AddConfigFlags(airway, &airway_config, /*required=*/false);
  airway->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-sim airway", "issue #3"); });

  auto* path = app.add_subcommand("path", "Plan a bronchoscope trajectory along the centreline (TUM)");
  std::string path_airway, path_out;
  int path_seed = 0, path_frames = 300, path_target = -1;
  double path_fps = 30.0;
  path->add_option("--airway", path_airway, "Airway folder (airway.ply, centerline.yaml)")->required();
  path->add_option("--out", path_out, "Output TUM file")->required();
  path->add_option("--seed", path_seed, "Random seed");
  path->add_option("--frames", path_frames, "Number of poses");
  path->add_option("--fps", path_fps, "Frame rate");
  path->add_option("--target", path_target, "Target branch id (default: random)");
  path->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-sim path", "issue #3"); });

  auto* render = app.add_subcommand("render", "Render depth (and RGB) at each pose of a trajectory");
  std::string mesh, poses, camera, render_out, style = "patient";
  bool rgb = false;
  render->add_option("--mesh", mesh, "Airway mesh (STL, OBJ, PLY; world mm)")->required();
  render->add_option("--poses", poses, "TUM trajectory")->required();
  render->add_option("--camera", camera, "Camera YAML")->required();
  render->add_option("--out", render_out, "Output sequence folder")->required();
  render->add_flag("--rgb", rgb, "Also render realistic frames");
  render->add_option("--style", style, "Frame style: phantom or patient");
  render->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-sim render", "issue #3"); });

  auto* dataset = app.add_subcommand("dataset", "Write cases x sequences of rendered data");
  std::string dataset_out;
  ddvnb::ConfigFlags dataset_config;
  ddvnb::AddConfigFlags(dataset, &dataset_config);
  dataset->add_option("--out", dataset_out, "Dataset root folder")->required();
  dataset->callback([&] { ddvnb::ThrowNotImplemented("ddvnb-sim dataset", "issue #3"); });

  return ddvnb::RunApp(app, argc, argv);
}
