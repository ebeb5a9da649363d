ddvnb_add_tests(ddvnb_losses_tests
  SOURCES consistency_losses_test.cc gan_losses_test.cc gradients_test.cc inverse_warp_test.cc pose_conversion_test.cc
  LIBS ddvnb_losses ddvnb_nets)
ddvnb_use_torch(ddvnb_losses_tests)
