# The default bronchoscope: 400x400 frames, ~120 deg diagonal field of view (about 101.5 deg horizontal),
# depth of field 1-200 mm. fx = (width / 2) / tan(hfov / 2); hfov = 2 atan(tan(60 deg) / sqrt(2)).
width: 400
height: 400
fx: 163.3
fy: 163.3
cx: 199.5
cy: 199.5
near: 1.0
far: 200.0
