# A tiny dataset for tests: one small airway, one short sequence at 64x64.
dataset:
  cases: 1
  sequences_per_case: 1
  seed: 7
  style: patient
  rgb: true
  depth: true
  camera: ../camera.yaml
  image_size: 64
  intrinsics_jitter: 0.05
  backend: raycast
airway:
  max_generation: 4
mesher:
  voxel_mm: 1.0
path:
  frames: 12
  fps: 30
