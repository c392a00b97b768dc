# Pareto front: angular-acceleration error vs array size a, with FIXED installation errors (1 mm position,
# 0.01 rad axis, uniform) and accelerometer noise sigma = 0.01 m/s^2 (about 1 mg): six dual units with
# tangent axes on the sphere of radius a, model 6, the paper's 1 Hz excitation with gravity along z.
# Each a minimises E|e_alpha|^2 = sigma^2 w'GDOP^2 / a^2 + (first-order installation part); w'GDOP is in
# front.csv. Noise and position-error terms fall like 1/a; the axis-error term, which sees the specific
# force field f + alpha x r + w x (w x r), falls more slowly, but at these magnitudes the error is close to
# 1/a over 10-100 mm: there is no knee, a larger array buys accuracy in proportion.
name: angular-error-size
description: "angular-acceleration error RMS vs sphere radius a, fixed 1 mm / 0.01 rad errors, noise 0.01 m/s^2"
n: 12
size: 0.035
mount: sphere
units: dual
axes: tangent
model: "6"
objective: w_gdop
constraints: []
references: [../layouts/paper-spherical-12.yaml]
solver: {name: ipopt, starts: 2, seed: 0}
sensitivity:
  model: "6"
  position_error: 0.001
  axis_error: 0.01
  distribution: uniform
  samples: 2000
  seed: 0
  gravity: true
  gravity_direction: [0, 0, 1]
  excitation:
    - sinusoid:
        frequency: 1.0
        linear_amplitude: [0.1, 0.5, 0.2]
        angular_acceleration_amplitude: [10, 5, 5]
        initial_angular_velocity: [0, 0, 0]
        steps: 100
  objective: {method: analytic, weights: {linear: 1.0, angular: 1.0}}
pareto: {objectives: [angular_error, size], values: [0.01, 0.015, 0.02, 0.03, 0.035, 0.05, 0.07, 0.1], starts: 1, noise_sigma: 0.01}
