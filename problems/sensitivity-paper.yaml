# The seed paper's installation-error analysis (Section III) as a problem file: its design problem
# (six dual-axis units on the a = 35 mm sphere, tangent axes, model 9) with a sensitivity: section
# holding the paper's error magnitudes and its 1 Hz time-domain excitation.
#   layout-opt sensitivity problems/layouts/paper-spherical-12.yaml --problem problems/sensitivity-paper.yaml
name: sensitivity-paper
description: "seed paper's Section III: delta_r = 1 mm, delta_theta = 0.01 rad, 1 Hz sinusoids, model 9"
n: 12
size: 0.035          # a [m]
mount: sphere
units: dual
axes: tangent
model: "9"
objective: gdop
constraints: []
solver: {name: ipopt, starts: 20, seed: 0}
sensitivity:
  model: "9"                 # decoder model (the paper's Eq. 9)
  position_error: 0.001      # delta_r [m], each component
  axis_error: 0.01           # delta_theta [rad], each of the two axis angles
  distribution: uniform      # uniform | normal
  scale_factor_error: 0.0    # relative (0: calibrated)
  bias_error: 0.0            # [m/s^2] (0: calibrated)
  samples: 4000
  seed: 0
  gravity: false             # true adds 9.80665 m/s^2 (standard gravity) along gravity_direction (body +z) to f = p'' + g
  gravity_direction: [0, 0, 1]
  excitation:
    - sinusoid:              # the paper's time-domain case: one period of 1 Hz, 100 steps
        frequency: 1.0                                # [Hz]
        linear_amplitude: [0.1, 0.5, 0.2]             # [m/s^2]
        angular_acceleration_amplitude: [10, 5, 5]    # [rad/s^2]; w integrated from w' (w(0) = 0)
        initial_angular_velocity: [0, 0, 0]           # [rad/s]
        steps: 100
  objective:
    method: analytic         # analytic (first order) | saa (sample average over fixed samples)
    saa_samples: 64
    weights: {linear: 1.0, angular: 1.0}   # w_l E|e_f|^2 + w_a a^2 E|e_w'|^2
