find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(ddvnb_sim
  airway_generator.cc
  airway_import.cc
  airway_mesher.cc
  airway_navigation.cc
  airway_tree.cc
  body_motion.cc
  branch_table.cc
  camera_path.cc
  centerline_accuracy.cc
  centerline_extractor.cc
  ct_like_surface.cc
  dataset_builder.cc
  depth_renderer.cc
  distance_transform.cc
  frame_artefacts.cc
  frame_shader.cc
  mesh_io.cc
  mesh_repair.cc
  mesh_simplifier.cc
  mesh_voxelizer.cc
  osmesa_renderer.cc
  raycast_renderer.cc
  scope_mask.cc
  sequence_scene.cc
  sequence_writer.cc
  triangle_mesh.cc
  voxel_grid.cc
)
target_link_libraries(ddvnb_sim PUBLIC ddvnb_core PRIVATE assimp::assimp embree PkgConfig::OSMESA)

add_executable(ddvnb-sim ddvnb_sim_main.cc)
target_link_libraries(ddvnb-sim PRIVATE ddvnb_sim)
