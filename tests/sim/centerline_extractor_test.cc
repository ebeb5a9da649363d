#include "sim/centerline_extractor.h"

#include <map>

#include <gtest/gtest.h>

#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "sim/camera_path.h"
#include "sim/centerline_accuracy.h"
#include "sim/ct_like_surface.h"
#include "sim/mesh_io.h"
#include "sim/mesh_repair.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// A scanner's frame: RAS-like axes (the model's LPS x and y reversed) and the patient hundreds of mm away.
Eigen::Isometry3d ScannerFromModel() {
  Eigen::Isometry3d scanner_from_model = Eigen::Isometry3d::Identity();
  scanner_from_model.linear() = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  scanner_from_model.translation() = Eigen::Vector3d(-23.5, 184.0, -612.0);
  return scanner_from_model;
}

// A generated airway (to generation 4), its surface as a CT segmentation gives it in a scanner's frame, written
// as STL and imported: repaired, its centreline extracted.
struct Imported {
  AirwayTree truth;  // the generator's, in its own frame
  AirwayTree extracted;
  MeshRepairSummary repair;
  CenterlineExtractionSummary summary;
  CtLikeSurfaceOptions ct;
};

// Generated airways of a seed, straight or (curvature > 0) curved and tapered.
struct Case {
  uint64_t seed;
  double curvature;
};

Imported Import(const Case& c) {
  const uint64_t seed = c.seed;
  Imported imported;
  AirwayGeneratorOptions generator;
  generator.max_generation = 4;
  generator.curvature = c.curvature;
  generator.taper = c.curvature > 0 ? 0.3 : 0.0;
  imported.truth = GenerateAirwayTree(generator, seed);
  AirwayMesherOptions mesher;
  mesher.voxel_mm = 0.7;
  const TriangleMesh model = MeshAirway(imported.truth, mesher);
  imported.ct.scanner_from_model = ScannerFromModel();
  const testing::TempDir dir;
  const std::string stl = dir.Path("ct_like.stl");
  const Branch& trachea = imported.truth.branches[0];
  SaveStl(CtLikeSurface(model, trachea.start_mm, trachea.Direction(), imported.ct, seed), stl);
  TriangleMesh surface = LoadMesh(stl);
  imported.repair = RepairMesh(&surface, MeshRepairOptions(), stl);
  imported.extracted = ExtractCenterline(surface, CenterlineExtractionOptions(), stl, &imported.summary);
  return imported;
}

const Imported& ImportedAirway(const Case& c) {
  static std::map<std::pair<uint64_t, double>, Imported> cache;
  const std::pair<uint64_t, double> key(c.seed, c.curvature);
  if (!cache.count(key)) cache[key] = Import(c);
  return cache[key];
}

class ImportedAirwayTest : public ::testing::TestWithParam<Case> {};

TEST_P(ImportedAirwayTest, TheCentrelineIsTheGeneratorsAxes) {
  const Imported& imported = ImportedAirway(GetParam());
  SCOPED_TRACE(imported.summary.BriefReport());
  EXPECT_GE(imported.repair.holes_capped, 1) << "the trachea's cut: " << imported.repair.BriefReport();
  EXPECT_TRUE(imported.repair.topology.Watertight()) << imported.repair.BriefReport();
  const CenterlineAccuracy accuracy =
      CompareCenterlines(imported.truth, imported.extracted, imported.ct.scanner_from_model);
  SCOPED_TRACE(accuracy.BriefReport());
  EXPECT_GE(accuracy.points_near_axis, 0.95);
  EXPECT_GE(accuracy.worst_coverage, 0.8);
  EXPECT_EQ(accuracy.extracted_count, accuracy.true_count);
  // Each branch's lobe is the one of the true branch its distal part lies in (its proximal part may lie in its
  // parent's lumen still), and its radius (a median, as the truth's) is the true one within a CT voxel.
  EXPECT_EQ(accuracy.lobe_mismatches, 0);
  EXPECT_LE(accuracy.max_radius_error_mm, imported.ct.voxel_mm);
}

TEST_P(ImportedAirwayTest, PathsStayInsideTheLumen) {
  const Imported& imported = ImportedAirway(GetParam());
  PathOptions options;
  options.targets = 4;
  options.target_generation = 4;
  PathSummary summary;
  const Trajectory poses = PlanPath(imported.extracted, options, 7, &summary);
  ASSERT_GT(poses.size(), 100u);
  EXPECT_GE(summary.deepest_generation, 3);
  const Eigen::Isometry3d model_from_scanner = imported.ct.scanner_from_model.inverse();
  for (const StampedPose& pose : poses)
    ASSERT_LT(imported.truth.SignedDistance(model_from_scanner * pose.world_from_cam.translation()),
              -0.5 * options.wall_margin_mm)
        << "at t = " << pose.timestamp_s;
}

INSTANTIATE_TEST_SUITE_P(Airways, ImportedAirwayTest, ::testing::Values(Case{3, 0}, Case{11, 0}, Case{5, 0.1}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return Cat("seed", info.param.seed, info.param.curvature > 0 ? "_curved" : "_straight");
                         });

}  // namespace
}  // namespace ddvnb
