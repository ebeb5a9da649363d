add_library(ddvnb_nets
  checkpoint.cc
  correlation.cc
  cpu_blas.cc
  depth_prediction.cc
  device.cc
  net_config.cc
  patch_discriminator.cc
  pose_net.cc
  resnet_generator.cc
  tensor_image.cc
  weight_average.cc
  trained_models.cc
)
# core for its exception family and atomic writes only.
target_link_libraries(ddvnb_nets PUBLIC ddvnb_core)
ddvnb_use_torch(ddvnb_nets)
