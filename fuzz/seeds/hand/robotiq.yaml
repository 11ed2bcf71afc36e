name: "robotiq-2f-85"
type: "parallel_jaw"
frame:
  approach: "+z"
  closing: "+x"
min_aperture: 0.0
max_aperture: 0.085
finger_width: 0.022
finger_depth: 0.05
finger_thickness: 0.01
pad_length: 0.03
palm:
  x: 0.15
  y: 0.075
  z: 0.1
max_force: 235.0
mu: 0.5
contact:
  model: "soft"
  patch_radius: 0.005
