# Dual-loop tracker, lite profile: depth maps at the depth net's 128x128, registration at 64x64.
profile: lite
image_size: 128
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
    algorithm: neldermead
    absolute_weight: 0.0
    threads: 2  # a registration renders on both cores (at most DDVNB_THREADS); beside the ego-motion loop
                # too, where it takes the core the loop leaves idle (docs/performance.md)
