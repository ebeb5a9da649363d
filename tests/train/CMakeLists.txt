ddvnb_add_tests(ddvnb_train_tests
  SOURCES depth_sequences_test.cc depth_trainer_test.cc distributed_test.cc frame_pairs_test.cc pose_overfit_test.cc pose_trainer_test.cc training_data_test.cc
          training_log_test.cc
  LIBS ddvnb_train ddvnb_sim)
ddvnb_use_torch(ddvnb_train_tests)
# The data-parallel test launches ddvnb-train processes as a cluster would.
add_dependencies(ddvnb_train_tests ddvnb-train)
target_compile_definitions(ddvnb_train_tests PRIVATE DDVNB_TRAIN_APP="$<TARGET_FILE:ddvnb-train>")
