# The README's hand example: a parallel jaw described in YAML (lengths in metres,
# forces in newtons). A Franka Hand with longer, wider fingers, as a lab might fit.
name: my-hand
type: parallel_jaw
frame:
  approach: +z
  closing: +x
min_aperture: 0.0
max_aperture: 0.08
finger_width: 0.025
finger_depth: 0.07
finger_thickness: 0.01
pad_length: 0.03
palm:
  x: 0.204
  y: 0.063
  z: 0.0584
max_force: 70.0
mu: 0.5
contact:
  model: soft
  patch_radius: 0.005
