#include "infer/initialisation.h"

#include <gtest/gtest.h>

#include "sim/airway_generator.h"
#include "sim/airway_mesher.h"
#include "sim/camera_path.h"
#include "sim/raycast_renderer.h"

namespace ddvnb {
namespace {

TEST(Initialisation, FindsTheFirstPoseOfASequenceInTheTrachea) {
  AirwayGeneratorOptions generator;
  generator.max_generation = 4;
  const AirwayTree tree = GenerateAirwayTree(generator, 12);
  AirwayMesherOptions mesher;
  mesher.voxel_mm = 1.0;
  const RaycastRenderer renderer(MeshAirway(tree, mesher));
  Camera camera;
  camera.width = camera.height = 64;
  camera.fx = camera.fy = 26.1;
  camera.cx = camera.cy = 31.5;
  PathOptions path;
  path.frames = 1;
  // 40 mm above the carina: the bifurcation ahead is what fixes a pose in a straight trachea (a cylinder's depth
  // is the same at every point of its axis).
  path.start_depth_mm = tree.branches[0].Length() - 40;
  const Eigen::Isometry3d truth = PlanPath(tree, path, 4).front().world_from_cam;
  const cv::Mat1f depth = renderer.RenderDepth(camera, truth);
  const RegistrationSummary found = InitializeAtTrachea(tree, depth, camera, renderer, RegistrationOptions());
  EXPECT_LT((found.world_from_cam.translation() - truth.translation()).norm(), 1.0) << found.BriefReport();
  EXPECT_GT(found.world_from_cam.linear().col(2).dot(truth.linear().col(2)), std::cos(2 * M_PI / 180));
  EXPECT_GT(found.ncc, 0.95);
}

}  // namespace
}  // namespace ddvnb
