data:
  root: out/train-lite/train
  generator_version: ddvnb-sim 0.1 (airway 1, path 1, shading 2)
  frames: 4800
