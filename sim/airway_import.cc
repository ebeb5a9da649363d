#include "sim/airway_import.h"

#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/markups_json.h"
#include "core/trajectory_plot.h"
#include "sim/mesh_io.h"

namespace ddvnb {

std::string AirwayImportSummary::BriefReport() const {
  return Cat("input: ", input_vertices, " vertices, ", input_faces, " faces\n", repair.BriefReport(), "\n",
             centerline.BriefReport());
}

namespace {

// Generation g of `generations` on the turbo colour map, BGR.
cv::Vec3b GenerationColor(int generation, int generations) {
  cv::Mat1b level(1, 1, uchar(255.0 * generation / std::max(generations, 1)));
  cv::Mat3b color;
  cv::applyColorMap(level, color, cv::COLORMAP_TURBO);
  return color(0, 0);
}

}  // namespace

cv::Mat3b PlotCenterline(const AirwayTree& tree, const TriangleMesh& surface) {
  std::vector<Segment3d> segments;
  std::vector<cv::Scalar> colors;
  for (const Branch& b : tree.branches) {
    const cv::Vec3b c = GenerationColor(b.generation, tree.MaxGeneration());
    const std::vector<CenterlinePoint> points = b.AxisPoints();
    for (size_t i = 1; i < points.size(); ++i) {
      segments.emplace_back(points[i - 1].position_mm, points[i].position_mm);
      colors.emplace_back(c[0], c[1], c[2]);
    }
  }
  return PlotTrajectories({}, {}, segments, surface.vertices, 400, colors);
}

void SaveCenterlineMarkups(const AirwayTree& tree, const std::string& path) {
  std::vector<MarkupsCurve> curves;
  for (const Branch& b : tree.branches) {
    MarkupsCurve curve;
    curve.name = Cat("branch ", b.id, b.lobe.empty() ? "" : " " + b.lobe);
    curve.description = Cat("generation ", b.generation, ", parent ", b.parent, ", radius ", b.radius_mm, " mm");
    for (const CenterlinePoint& p : b.AxisPoints()) curve.points_mm.push_back(p.position_mm);
    const cv::Vec3b c = GenerationColor(b.generation, tree.MaxGeneration());
    curve.color = {c[2] / 255.0, c[1] / 255.0, c[0] / 255.0};
    curves.push_back(curve);
  }
  WriteMarkupsJson(path, curves);
}

void SaveAirwayFolder(const AirwayTree& tree, const TriangleMesh& surface, const std::string& dir) {
  std::filesystem::create_directories(dir);
  SavePly(surface, (std::filesystem::path(dir) / "airway.ply").string());
  SaveCenterline(tree, (std::filesystem::path(dir) / "centerline.yaml").string());
  SaveCenterlineMarkups(tree, (std::filesystem::path(dir) / "centerline.mrk.json").string());
}

ImportedAirway ImportAirway(const std::string& mesh_path, const AirwayImportOptions& options,
                            const std::string& out_dir) {
  ImportedAirway imported;
  imported.surface = LoadMesh(mesh_path);
  TriangleMesh& mesh = imported.surface;
  AirwayImportSummary& summary = imported.summary;
  summary.input_vertices = static_cast<int>(mesh.vertices.size());
  summary.input_faces = static_cast<int>(mesh.faces.size());
  const double extent = mesh.Bounds().sizes().maxCoeff();
  if (!(extent >= 30 && extent <= 1000))
    throw Error(Cat(mesh_path, ": the surface is ", extent,
                    " units across, and an airway is 30-1000 mm: is it in millimetres (not metres, not voxels)?"));
  summary.repair = RepairMesh(&mesh, options.repair, mesh_path);
  imported.tree = ExtractCenterline(mesh, options.centerline, mesh_path, &summary.centerline);
  SaveAirwayFolder(imported.tree, mesh, out_dir);
  const std::filesystem::path dir(out_dir);
  SaveCenterlineCsv(imported.tree, (dir / "centerline.csv").string());
  WriteImage((dir / "centerline.png").string(), PlotCenterline(imported.tree, mesh));
  return imported;
}

}  // namespace ddvnb
