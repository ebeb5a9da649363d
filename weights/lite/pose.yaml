profile: lite
image_size: 128
z_max_mm: 150
device: auto
pose_net:
  width: 0.125
  correlation: {max_displacement: 4, stride: 1}
  translation_scale_mm: 10
  rotation_scale_rad: 0.2
train:
  epochs: 40
  lr: 3.0e-4
  lr_decay: 0.9
  pairs_per_epoch: 2000
  batch_size: 8
  seed: 1
  max_frame_gap: 10
  rotation_weight: 100
