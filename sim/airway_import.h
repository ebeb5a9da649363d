#pragma once
// A patient's airway from a surface segmented from CT (STL, OBJ or PLY, in mm, in the scanner's frame): the
// surface repaired, its centreline extracted, and the folder every command reads written: airway.ply (the
// repaired surface, in the input's frame), centerline.yaml, centerline.csv and centerline.png.
#include <string>

#include <opencv2/core.hpp>

#include "sim/centerline_extractor.h"
#include "sim/mesh_repair.h"

namespace ddvnb {

struct AirwayImportOptions {
  MeshRepairOptions repair;
  CenterlineExtractionOptions centerline;
};

struct AirwayImportSummary {
  int input_vertices = 0, input_faces = 0;
  MeshRepairSummary repair;
  CenterlineExtractionSummary centerline;
  std::string BriefReport() const;  // three lines: input, repair, centreline
};

// What an import wrote: the repaired surface and its centreline.
struct ImportedAirway {
  TriangleMesh surface;
  AirwayTree tree;
  AirwayImportSummary summary;
};

// Throws Error naming `mesh_path` for an unreadable or empty mesh, one whose size says it is not in millimetres
// (an airway is 30-1000 mm across), one non-manifold beyond repair, or one with no airway-like tube in it.
ImportedAirway ImportAirway(const std::string& mesh_path, const AirwayImportOptions& options,
                            const std::string& out_dir);

// The surface's vertices and the centreline from three sides, each branch coloured by its generation.
cv::Mat3b PlotCenterline(const AirwayTree& tree, const TriangleMesh& surface);

// The centreline for 3D Slicer: one Markups curve per branch ("branch 3 RUL"), coloured by generation as in
// PlotCenterline, in the model's frame (core/markups_json.h), written atomically.
void SaveCenterlineMarkups(const AirwayTree& tree, const std::string& path);

// An airway folder, as every command reads it: DIR/airway.ply, DIR/centerline.yaml and DIR/centerline.mrk.json.
void SaveAirwayFolder(const AirwayTree& tree, const TriangleMesh& surface, const std::string& dir);

}  // namespace ddvnb
