# The default bronchoscope: 400x400 frames through a fisheye lens (OpenCV's equidistant model with a little barrel
# distortion) that sees 120 deg across the frame's width and height (60 deg off the axis at the middle of each edge:
# fx = 200 / theta_d(60 deg)), the corners ~85 deg; depth of field 1-200 mm. Frames are undistorted to a pinhole of
# fx = 163.3 (~120 deg diagonal, ~101.5 deg across: the view the nets are trained on), cx, cy kept.
width: 400
height: 400
fx: 194.6
fy: 194.6
cx: 199.5
cy: 199.5
near: 1.0
far: 200.0
distortion_model: fisheye
k1: -0.02
k2: 0.003
k3: 0
k4: 0
undistorted_fx: 163.3
undistorted_fy: 163.3
