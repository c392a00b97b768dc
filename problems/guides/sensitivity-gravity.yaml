# Guide example (docs/guides/sensitivity.md): the seed paper's installation errors (1 mm, 0.01 rad,
# uniform) plus a calibrated part's residual scale-factor (0.1 %) and bias (0.01 m/s^2) errors, with
# gravity along body +z, under the paper's 1 Hz excitation; decoded with model 9.
#   layout-opt sensitivity problems/layouts/paper-spherical-12.yaml --problem problems/guides/sensitivity-gravity.yaml
name: sensitivity-gravity
description: "paper's installation errors + scale/bias residuals, gravity on, model 9 (user guide example)"
n: 12
size: 0.035          # a [m]
mount: sphere
units: dual
axes: tangent
model: "9"
objective: gdop
solver: {name: ipopt, starts: 4, seed: 0}
sensitivity:
  model: "9"
  position_error: 0.001      # delta_r [m], each component
  axis_error: 0.01           # delta_theta [rad], each of the two axis angles
  distribution: uniform
  scale_factor_error: 0.001  # relative
  bias_error: 0.01           # [m/s^2]
  samples: 4000
  seed: 0
  gravity: true              # adds 9.81 m/s^2 along gravity_direction to f = p'' + g
  gravity_direction: [0, 0, 1]
  excitation:
    - sinusoid: {frequency: 1.0, linear_amplitude: [0.1, 0.5, 0.2],
                 angular_acceleration_amplitude: [10, 5, 5], steps: 100}
