data:
  root: out/train-fisheye/train
  generator_version: ddvnb-sim 0.1 (airway 1, path 2, shading 3)
  frames: 16264
  fingerprint: 32579 files, 776550253 bytes, crc32 f10308b1
