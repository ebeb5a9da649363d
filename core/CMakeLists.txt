add_library(ddvnb_core
  app.cc
  atomic_file.cc
  camera.cc
  curve_plot.cc
  depth_metrics.cc
  folder_lock.cc
  frame_preparation.cc
  frame_store.cc
  config.cc
  image_io.cc
  input_guard.cc
  interrupt.cc
  json_number.cc
  log.cc
  markups_json.cc
  mosaic.cc
  parallel.cc
  progress.cc
  se3.cc
  stderr_capture.cc
  trajectory_io.cc
  trajectory_metrics.cc
  trajectory_plot.cc
  video_input.cc
)
target_link_libraries(ddvnb_core PUBLIC
  Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp CLI11::CLI11 ZLIB::ZLIB Threads::Threads)
