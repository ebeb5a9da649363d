add_library(ddvnb_train
  depth_sequences.cc
  depth_trainer.cc
  distributed.cc
  frame_pairs.cc
  frame_sequences.cc
  pose_trainer.cc
  training_data.cc
  training_log.cc
)
target_link_libraries(ddvnb_train PUBLIC ddvnb_core ddvnb_losses ddvnb_nets)
ddvnb_use_torch(ddvnb_train)

add_executable(ddvnb-train ddvnb_train_main.cc)
target_link_libraries(ddvnb-train PRIVATE ddvnb_train)
ddvnb_use_torch(ddvnb-train)
