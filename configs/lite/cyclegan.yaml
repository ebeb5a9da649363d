# CycleGAN baseline: the same nets and schedule with every consistency weight 0; lite profile.
profile: lite
image_size: 128
z_max_mm: 150
device: auto
g_depth: {ngf: 8, n_blocks: 4}
g_image: {ngf: 8, n_blocks: 4}
d_depth: {ndf: 16, n_layers: 3}
d_image: {ndf: 16, n_layers: 3}
losses:
  beta: 10             # cycle
  gamma: 5             # identity (absolute)
  delta: 1             # adversarial
  tau1: 0            # L_rec_xhat, after warmup
  tau2: 0            # L_rec_x, after warmup
  eta: 0            # L_gc, after warmup
  warmup_epochs: 3     # tau1 = tau2 = eta = 0 before (paper: 10 of 110 epochs; lite: 3 of 16)
  pose_gradients: false  # P^ detached: the pose net stays frozen
train:
  epochs: 16
  decay_epochs: 4        # lr falls linearly over the last 4: GAN epochs wander less
  lr: 2.0e-4             # CycleGAN's rate (paper: 1e-4 over 110 epochs; lite has 12 short ones)
  betas: [0.5, 0.999]
  batch_size: 1
  seed: 1
  max_frame_gap: 5
  image_pool: 50
  pairs_per_epoch: 200   # ~0.4 s a pair at 128x128 on 2 CPU cores: ~20 min in all
  validation_frames: 32
  ema_decay: 0.998       # G_depth averaged over ~500 steps: steadier than the last step (docs/performance.md)
