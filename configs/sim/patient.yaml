# Patient-style dataset: realistic red mucosa with vessels and rings, 9 airways ("patients"), one whole
# bronchoscopy each (into both lungs to generation 5 and back out, ~3000 frames), through the default fisheye
# (configs/camera.yaml), with real frames' artefacts at typical rates.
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
artefacts:                     # ArtefactOptions::Typical() (render --artefacts)
  motion_blur_exposure: 0.5
  specular_saturation: 0.004
  occlusion_rate: 0.03
  exposure_jump_rate: 0.02
  dark_frame_rate: 0.004
