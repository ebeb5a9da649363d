# Ego-motion (pose) net, lite profile: 128x128, narrow (width 1/8 of FlowNetC), 9x9 correlation; sized by
# measurement so G_depth + pose net forward stay under 25 ms a frame on 2 CPU cores (docs/performance.md).
profile: lite
image_size: 128
z_max_mm: 150
device: auto
pose_net:
  width: 0.125
  correlation: {max_displacement: 4, stride: 1}
  translation_scale_mm: 10
  rotation_scale_rad: 0.2
  mean_depth_input: false  # the pair's mean depth as an input: 0.47 against 0.52 mm held-out error (true depth,
                           # seed 1), but no better on the depth net's output (3 selection airways, ego-motion
                           # alone: 0.49 mm / 0.61 deg per frame against 0.49 / 0.60; CHANGELOG.md)
train:
  epochs: 40
  lr: 3.0e-4
  lr_decay: 0.9          # per epoch
  pairs_per_epoch: 2000
  batch_size: 8
  seed: 1
  max_frame_gap: 10        # pairs (a, b) with |b - a| <= g frames; covers the tracker's m = 10
  rotation_weight: 100     # w of the pose loss
