# Ego-motion (pose) net, paper profile: 256x256, FlowNetC widths and 21x21 displacements; for a GPU.
profile: paper
image_size: 256
z_max_mm: 150
device: auto
pose_net:
  width: 1.0
  correlation: {max_displacement: 20, stride: 2}
  translation_scale_mm: 10
  rotation_scale_rad: 0.2
train:
  epochs: 300
  lr: 1.0e-5
  batch_size: 8
  seed: 1
  max_frame_gap: 10        # the paper draws n in [-5, 5]; its loop (track.yaml, m = 10 at 30 fps) asks for pairs up to
                           # 10 frames apart, which a net trained on 5 never saw: kept at 10, as in the lite profile
  rotation_weight: 100
