ddvnb_add_tests(ddvnb_nets_tests
  SOURCES checkpoint_test.cc correlation_test.cc depth_prediction_test.cc net_config_test.cc nets_shapes_test.cc
          weight_average_test.cc device_test.cc cpu_blas_test.cc
  LIBS ddvnb_nets)
ddvnb_use_torch(ddvnb_nets_tests)
