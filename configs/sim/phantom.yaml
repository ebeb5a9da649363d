# Phantom-style dataset: one silicone airway, right-lung sequences (the paper trains on the right lung and
# tests on the left; make the left-lung set with --set path.side=left --set dataset.seed=...).
dataset:
  cases: 1
  sequences_per_case: 8
  seed: 77
  style: phantom
  rgb: true
  depth: true
  camera: ../camera.yaml
  image_size: 256
  intrinsics_jitter: 0.0
  backend: raycast
airway:
  max_generation: 7
mesher:
  voxel_mm: 0.5
path:
  frames: 0                    # the whole procedure: into the one lung and back out
  targets: 1
  fps: 30
  side: right
