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

// A hand-made tree in a frame with the trachea along -z: each branch a polyline through `points` of one radius,
// every 1 mm.
class LobeTree {
 public:
  int Add(int parent, const std::vector<Eigen::Vector3d>& points, double radius_mm) {
    Branch b;
    b.id = static_cast<int>(tree.branches.size());
    b.parent = parent;
    b.generation = parent < 0 ? 0 : tree.branches[parent].generation + 1;
    b.radius_mm = radius_mm;
    for (size_t i = 1; i < points.size(); ++i) {
      const double length = (points[i] - points[i - 1]).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(length)));
      for (int k = (i == 1 ? 0 : 1); k <= steps; ++k)
        b.polyline.push_back({points[i - 1] + (points[i] - points[i - 1]) * (double(k) / steps), radius_mm});
    }
    b.start_mm = b.polyline.front().position_mm;
    b.end_mm = b.polyline.back().position_mm;
    if (parent >= 0) tree.branches[parent].children.push_back(b.id);
    tree.branches.push_back(b);
    return b.id;
  }
  AirwayTree tree;
};

// The cosine to the trachea's direction (-z) of where a branch heads over its first three radii.
double InitialDirectionCosine(const Branch& b) {
  for (const CenterlinePoint& p : b.polyline)
    if ((p.position_mm - b.start_mm).norm() >= 3 * b.radius_mm) return -(p.position_mm - b.start_mm).normalized().z();
  return -(b.end_mm - b.start_mm).normalized().z();
}

// Trachea, main bronchi and the left lobar bronchi as the anatomy has them (x: the patient's left, y: posterior).
struct TreeToTheLobes {
  LobeTree t;
  int rmb = 0;
  const Eigen::Vector3d carina{0, 0, -110};
  TreeToTheLobes() {
    const int trachea = t.Add(-1, {{0, 0, 0}, carina}, 8.5);
    rmb = t.Add(trachea, {carina, carina + Eigen::Vector3d(-9, 0, -20)}, 7);
    const Eigen::Vector3d lmb_end = carina + Eigen::Vector3d(30, 0, -36);
    const int lmb = t.Add(trachea, {carina, lmb_end}, 6);
    t.Add(lmb, {lmb_end, lmb_end + Eigen::Vector3d(9, -3, 6)}, 4.5);    // LUL: lateral and up
    t.Add(lmb, {lmb_end, lmb_end + Eigen::Vector3d(4, 0, -14)}, 4.8);   // LLL: down
  }
  std::string Lobe(int id) const { return t.tree.branches[id].lobe; }
};

TEST(LabelLobesTest, ABowedMiddleLobeBronchusThatStartsDownwardIsStillTheNarrowerOne) {
  TreeToTheLobes airway;
  const Eigen::Vector3d rmb_end = airway.t.tree.branches[airway.rmb].end_mm;
  const int rul = airway.t.Add(airway.rmb, {rmb_end, rmb_end + Eigen::Vector3d(-12, 0, 4)}, 4.4);
  const Eigen::Vector3d bi_end = rmb_end + Eigen::Vector3d(-3, 0, -22);
  const int bi = airway.t.Add(airway.rmb, {rmb_end, bi_end}, 5.8);
  // The middle lobe's bronchus leaves straight down for 12 mm, then bows forwards; the lower lobe's leaves a little
  // sideways and goes on down. By direction alone the middle one would be the lower.
  const int rml = airway.t.Add(bi, {bi_end, bi_end + Eigen::Vector3d(0, 0, -12), bi_end + Eigen::Vector3d(0, -12, -16)}, 3.5);
  const int rll = airway.t.Add(bi, {bi_end, bi_end + Eigen::Vector3d(-6, 3, -12), bi_end + Eigen::Vector3d(-8, 4, -26)}, 4.8);
  ASSERT_GT(InitialDirectionCosine(airway.t.tree.branches[rml]), InitialDirectionCosine(airway.t.tree.branches[rll]));
  LabelLobes(&airway.t.tree);
  EXPECT_EQ(airway.Lobe(airway.rmb), "RMB");
  EXPECT_EQ(airway.Lobe(rul), "RUL");
  EXPECT_EQ(airway.Lobe(bi), "BI");
  EXPECT_EQ(airway.Lobe(rml), "RML");
  EXPECT_EQ(airway.Lobe(rll), "RLL");
  EXPECT_EQ(airway.Lobe(3), "LUL");
  EXPECT_EQ(airway.Lobe(4), "LLL");
}

TEST(LabelLobesTest, LobarBronchiThatLeaveTheRightMainBronchusTogether) {
  // The bronchus intermedius too short to resolve: the middle and lower lobes' bronchi share its stretch, then part.
  TreeToTheLobes airway;
  const Eigen::Vector3d rmb_end = airway.t.tree.branches[airway.rmb].end_mm;
  const Eigen::Vector3d bi_end = rmb_end + Eigen::Vector3d(-2, 0, -14);
  const int rml = airway.t.Add(airway.rmb, {rmb_end, bi_end, bi_end + Eigen::Vector3d(0, -10, -6)}, 5.2);
  const int rul = airway.t.Add(airway.rmb, {rmb_end, rmb_end + Eigen::Vector3d(-12, 0, 4)}, 4.4);
  const int rll = airway.t.Add(airway.rmb, {rmb_end, bi_end, bi_end + Eigen::Vector3d(-4, 2, -16)}, 5.2);
  // The lower lobe's narrows less beyond the split.
  for (CenterlinePoint& p : airway.t.tree.branches[rml].polyline)
    if ((p.position_mm - rmb_end).norm() > 15) p.radius_mm = 3.4;
  for (CenterlinePoint& p : airway.t.tree.branches[rll].polyline)
    if ((p.position_mm - rmb_end).norm() > 15) p.radius_mm = 4.6;
  LabelLobes(&airway.t.tree);
  EXPECT_EQ(airway.Lobe(rul), "RUL");
  EXPECT_EQ(airway.Lobe(rml), "RML");
  EXPECT_EQ(airway.Lobe(rll), "RLL");
}

INSTANTIATE_TEST_SUITE_P(Airways, ImportedAirwayTest, ::testing::Values(Case{3, 0}, Case{11, 0}, Case{5, 0.1}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return Cat("seed", info.param.seed, info.param.curvature > 0 ? "_curved" : "_straight");
                         });

}  // namespace
}  // namespace ddvnb
