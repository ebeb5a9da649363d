# Patient-style dataset: realistic red mucosa with vessels and rings, 9 airways ("patients"), one whole
# bronchoscopy each (into both lungs to generation 5 and back out, ~3000 frames).
dataset:
  cases: 9
  sequences_per_case: 1
  seed: 2024
  style: patient
  rgb: true
  depth: true
  camera: ../camera.yaml
  image_size: 256
  intrinsics_jitter: 0.1       # the pose net sees varied intrinsics, as the paper trains it
  backend: raycast
airway:
  trachea_length_mm: [100, 120]
  trachea_diameter_mm: [15, 20]
  max_generation: 7
  min_diameter_mm: 1.5
mesher:
  voxel_mm: 0.5
  blend_mm: 1.0
path:
  frames: 0                    # the whole procedure; N: its first N frames
  fps: 30
  speed_mm_s: [3, 15]
  wall_margin_mm: 2.0
