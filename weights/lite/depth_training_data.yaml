real:
  root: out/train-fisheye/train
  generator_version: ddvnb-sim 0.1 (airway 1, path 2, shading 3)
  frames: 16264
  fingerprint: 32579 files, 776550253 bytes, crc32 f10308b1
virtual:
  root: out/train-fisheye/train
  generator_version: ddvnb-sim 0.1 (airway 1, path 2, shading 3)
  frames: 16264
  fingerprint: 32579 files, 776550253 bytes, crc32 f10308b1
validation:
  root: out/train-fisheye/validation
  generator_version: ddvnb-sim 0.1 (airway 1, path 2, shading 3)
  frames: 32
  fingerprint: 6269 files, 141079958 bytes, crc32 1ce6f6fb
