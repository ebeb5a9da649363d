ddvnb_add_tests(ddvnb_infer_tests
  SOURCES flow_ego_motion_test.cc centreline_search_test.cc ego_motion_eval_test.cc registration_test.cc start_eval_test.cc shipped_weights_test.cc sources_test.cc track_job_test.cc
          posterior_wall_test.cc tracker_test.cc tracking_confidence_test.cc wall_view_test.cc
  LIBS ddvnb_infer ddvnb_sim)
ddvnb_use_torch(ddvnb_infer_tests)
