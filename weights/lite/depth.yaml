profile: lite
image_size: 128
z_max_mm: 150
device: auto
g_depth: {ngf: 8, n_blocks: 4}
g_image: {ngf: 8, n_blocks: 4}
d_depth: {ndf: 16, n_layers: 3}
d_image: {ndf: 16, n_layers: 3}
losses:
  beta: 10
  gamma: 5
  delta: 1
  tau1: 0.3
  tau2: 5
  eta: 5
  warmup_epochs: 3
  pose_gradients: false
train:
  epochs: 16
  decay_epochs: 4
  lr: 2.0e-4
  betas: [0.5, 0.999]
  batch_size: 1
  seed: 1
  max_frame_gap: 5
  image_pool: 50
  pairs_per_epoch: 200
  validation_frames: 32
  ema_decay: 0.998
  keep_epoch_weights: true
