# The world is not the model: the patient style with CT-to-body mismatch (a static 2 mm RMS deformation, breathing
# of 5 mm in the lower lobes) and real frames' artefacts at typical rates. Each case's airway.ply stays the model
# the tracker registers against; its frames are rendered from the body, poses.txt is the truth on the model and
# poses_body.txt the scope in the body. The camera is the default fisheye (configs/camera.yaml).
dataset:
  cases: 9
  sequences_per_case: 1
  seed: 2025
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
mismatch:
  static_rms_mm: 2.0
  static_wavelength_mm: 60
  breathing_mm: 5.0            # at the tree's lowest point; breathing_trachea_mm (1) in the trachea
  breathing_period_s: 4.0
artefacts:                     # ArtefactOptions::Typical() (render --artefacts)
  motion_blur_exposure: 0.5
  specular_saturation: 0.004
  occlusion_rate: 0.03
  exposure_jump_rate: 0.02
  dark_frame_rate: 0.004
