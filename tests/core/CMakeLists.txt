ddvnb_add_tests(ddvnb_core_tests
  SOURCES atomic_file_test.cc camera_test.cc csv_plot_test.cc curve_plot_test.cc frame_preparation_test.cc config_test.cc depth_metrics_test.cc folder_lock_test.cc
          image_io_test.cc input_guard_test.cc json_text_test.cc markups_json_test.cc stderr_capture_test.cc progress_test.cc mosaic_test.cc parallel_test.cc se3_test.cc trajectory_plot_test.cc video_input_test.cc video_output_test.cc lens_rays_test.cc
          trajectory_io_test.cc trajectory_metrics_test.cc
  LIBS ddvnb_core)
