ddvnb_add_tests(ddvnb_sim_tests
  SOURCES airway_generator_test.cc body_motion_test.cc scope_mask_test.cc frame_artefacts_test.cc airway_mesher_test.cc airway_navigation_test.cc centerline_extractor_test.cc mesh_repair_test.cc mesh_voxelizer_test.cc airway_tree_test.cc branch_table_test.cc camera_path_test.cc
          dataset_builder_test.cc frame_shader_test.cc mesh_io_test.cc mesh_simplifier_test.cc renderer_test.cc triangle_mesh_test.cc
  LIBS ddvnb_sim)
