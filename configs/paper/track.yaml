# Dual-loop tracker, paper profile: depth maps at 256x256, registration at 64x64.
profile: paper
image_size: 256
z_max_mm: 150
device: auto
tracker:
  mode: er               # er (dual loop), e (ego-motion only), r (registration only)
  schedule: offline      # offline (deterministic) or realtime (registration on a worker thread)
  m: 10                  # frames per registration loop (paper: 10 at 30 fps, 3 at 10-15 fps)
  lost_ncc: 0.6
  recover: true
  recovery_scale: 2.0
  realtime_fps: 30
  registration:
    size: 64
    max_translation_mm: 10
    max_rotation_deg: 20
    tolerance: 0.01
    max_evaluations: 800
    min_ncc: 0.9
    algorithm: neldermead  # the paper's Powell (praxis) is less accurate and slower here: docs/performance.md
    absolute_weight: 0.0
    threads: 2  # a registration renders on both cores (at most DDVNB_THREADS); beside the ego-motion loop
                # too, where it takes the core the loop leaves idle (docs/performance.md)
