add_library(ddvnb_losses
  consistency_losses.cc
  gan_losses.cc
  image_pool.cc
  inverse_warp.cc
  pose_conversion.cc
  pose_loss.cc
)
target_link_libraries(ddvnb_losses PUBLIC ddvnb_core)
ddvnb_use_torch(ddvnb_losses)
