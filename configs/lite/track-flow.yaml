# Dual-loop tracker with flow ego-motion, lite profile: configs/lite/track.yaml (the paper's dual loop) with the
# ego-motion measured from the frames' texture (infer/flow_ego_motion.h) on the airway model's depth at the
# reference, most of the registration's step along the optical axis and half its roll left to it, and log depth
# compared. Corners lost within a loop are replaced, and frames whose texture gives out go on at their loop's rate
# (the faint silicone of the phantom styles; docs/results.md).
profile: lite
image_size: 128
z_max_mm: 150
device: auto
tracker:
  mode: er               # er (dual loop), e (ego-motion only), r (registration only)
  schedule: offline      # offline (deterministic) or realtime (registration on a worker thread)
  m: 10                  # frames per registration loop (paper: 10 at 30 fps, 3 at 10-15 fps)
  lost_ncc: 0.6
  lost_correction_mm: 5        # a registration that moves the pose further marks a loss (the default 10): chosen
                               # on 39 whole procedures of the selection sets (docs/tuning.md)
  wall_frames: no_loss         # a reference facing the wall (infer/wall_view.h): a failed registration there is no
                               # loss and searches nothing; chosen on 14 selection procedures (docs/results.md)
  recover: true
  recovery_scale: 2.0
  realtime_fps: 30
  ego_motion: flow             # net (the paper's ego-motion net) or flow; the net answers where flow finds no texture
  ego_reference_depth: model   # estimate (the depth net's) or model (the airway model at the reference's pose)
  axial_correction: 0.1        # share of registration's step along the optical axis applied (1 = the paper);
                               # chosen on whole procedures of the protocols' selection sets (docs/results.md)
  roll_correction: 0.5         # share of registration's turn about the optical axis applied (1 = the paper): depth
                               # does not see roll in a round tube; chosen on 6 whole procedures (CHANGELOG.md)
  flow:
    max_corners: 300
    window_px: 11              # Lucas-Kanade window side (odd)
    texture_sigma_px: 3        # scale of the shading taken out of the texture the flow follows (px at 128 px);
                               # 5 follows closer loop by loop, not whole procedures (docs/performance.md)
    presmooth_px: 0            # smoothing of the grey levels first (px at 128 px): a coded video's flow follows
                               # closer with 1, clean frames' less, and neither holds a coded whole procedure
                               # (`ddvnb-infer ego-eval`; docs/performance.md, Compressed video)
    max_depth_mm: 60           # corners deeper than this are not followed
    reprojection_px: 1.0       # PnP RANSAC inlier threshold
    min_inliers: 12
    top_up_below: 100          # fewer corners followed after a solve: new ones of that frame are added (0: never)
  registration:
    size: 64
    max_translation_mm: 10
    max_rotation_deg: 20
    tolerance: 0.01
    max_evaluations: 800
    min_ncc: 0.9
    algorithm: neldermead
    absolute_weight: 0.0
    compared: log_depth        # NCC of log depth: the near wall, where the depth net is right, weighs as much as
                               # the far lumen it reads short (the paper: depth; docs/results.md)
    threads: 2                 # a registration renders on both cores (at most DDVNB_THREADS); beside the
                               # ego-motion loop too, where it takes the core the loop leaves idle (docs/performance.md)
