ddvnb_add_tests(ddvnb_train_tests
  SOURCES pose_trainer_test.cc
  LIBS ddvnb_train ddvnb_sim)
ddvnb_use_torch(ddvnb_train_tests)
