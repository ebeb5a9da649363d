real:
  root: out/train-lite/train
  generator_version: ddvnb-sim 0.1 (airway 1, path 2, shading 2)
  frames: 16264
  fingerprint: 32567 files, 770485973 bytes, crc32 38937204
virtual:
  root: out/train-lite/train
  generator_version: ddvnb-sim 0.1 (airway 1, path 2, shading 2)
  frames: 16264
  fingerprint: 32567 files, 770485973 bytes, crc32 38937204
validation:
  root: out/train-lite/validation
  generator_version: ddvnb-sim 0.1 (airway 1, path 2, shading 2)
  frames: 32
  fingerprint: 6267 files, 139575273 bytes, crc32 77712577
