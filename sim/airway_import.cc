#include "sim/airway_import.h"

#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/trajectory_plot.h"
#include "sim/mesh_io.h"

namespace ddvnb {

std::string AirwayImportSummary::BriefReport() const {
  return Cat("input: ", input_vertices, " vertices, ", input_faces, " faces\n", repair.BriefReport(), "\n",
             centerline.BriefReport());
}

cv::Mat3b PlotCenterline(const AirwayTree& tree, const TriangleMesh& surface) {
  std::vector<Segment3d> segments;
  std::vector<cv::Scalar> colors;
  const int generations = std::max(tree.MaxGeneration(), 1);
  for (const Branch& b : tree.branches) {
    cv::Mat1b level(1, 1, uchar(255.0 * b.generation / generations));
    cv::Mat3b color;
    cv::applyColorMap(level, color, cv::COLORMAP_TURBO);
    const cv::Vec3b c = color(0, 0);
    std::vector<Eigen::Vector3d> points;
    for (const CenterlinePoint& p : b.polyline) points.push_back(p.position_mm);
    if (points.empty()) points = {b.start_mm, b.end_mm};
    for (size_t i = 1; i < points.size(); ++i) {
      segments.emplace_back(points[i - 1], points[i]);
      colors.emplace_back(c[0], c[1], c[2]);
    }
  }
  return PlotTrajectories({}, {}, segments, surface.vertices, 400, colors);
}

AirwayImportSummary ImportAirway(const std::string& mesh_path, const AirwayImportOptions& options,
                                 const std::string& out_dir) {
  TriangleMesh mesh = LoadMesh(mesh_path);
  AirwayImportSummary summary;
  summary.input_vertices = static_cast<int>(mesh.vertices.size());
  summary.input_faces = static_cast<int>(mesh.faces.size());
  const double extent = mesh.Bounds().sizes().maxCoeff();
  if (!(extent >= 30 && extent <= 1000))
    throw Error(Cat(mesh_path, ": the surface is ", extent,
                    " units across, and an airway is 30-1000 mm: is it in millimetres (not metres, not voxels)?"));
  summary.repair = RepairMesh(&mesh, options.repair, mesh_path);
  const AirwayTree tree = ExtractCenterline(mesh, options.centerline, mesh_path, &summary.centerline);
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path dir(out_dir);
  SavePly(mesh, (dir / "airway.ply").string());
  SaveCenterline(tree, (dir / "centerline.yaml").string());
  SaveCenterlineCsv(tree, (dir / "centerline.csv").string());
  WriteImage((dir / "centerline.png").string(), PlotCenterline(tree, mesh));
  return summary;
}

}  // namespace ddvnb
