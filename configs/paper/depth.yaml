# DD-VNB depth net: CycleGAN + view consistency (tau1, tau2) + geometry consistency (eta); paper profile.
profile: paper
image_size: 256
z_max_mm: 150
device: auto
g_depth: {ngf: 64, n_blocks: 9}
g_image: {ngf: 64, n_blocks: 9}
d_depth: {ndf: 64, n_layers: 3}
d_image: {ndf: 64, n_layers: 3}
losses:
  beta: 10             # cycle
  gamma: 5             # identity (absolute)
  delta: 1             # adversarial
  tau1: 0.3            # L_rec_xhat, after warmup
  tau2: 5            # L_rec_x, after warmup
  eta: 5            # L_gc, after warmup
  warmup_epochs: 10    # tau1 = tau2 = eta = 0 before
  pose_gradients: false  # P^ detached: the pose net stays frozen
train:
  epochs: 110
  lr: 1.0e-4
  betas: [0.5, 0.999]
  batch_size: 1
  seed: 1
  max_frame_gap: 5
  image_pool: 50
