find_package(NLopt REQUIRED)

add_library(ddvnb_infer
  flow_ego_motion.cc
  centreline_search.cc
  ego_motion_eval.cc
  start_eval.cc
  registration.cc
  sources.cc
  track_job.cc
  tracker.cc
  posterior_wall.cc
  tracking_confidence.cc
  wall_view.cc
)
target_link_libraries(ddvnb_infer PUBLIC ddvnb_core ddvnb_sim ddvnb_nets PRIVATE ddvnb_stream NLopt::nlopt)
ddvnb_use_torch(ddvnb_infer)

add_executable(ddvnb-infer ddvnb_infer_main.cc)
target_link_libraries(ddvnb-infer PRIVATE ddvnb_infer)
ddvnb_use_torch(ddvnb-infer)
