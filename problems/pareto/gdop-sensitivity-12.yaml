# Pareto front: GDOP vs installation-error sensitivity, N = 12 on the paper's sphere (a = 35 mm), six
# dual-axis units with tangent axes, decoded with model 6 (the extra terms are not available with model 9's
# face-pattern pieces). Sensitivity = sqrt(E|e_f|^2 + a^2 E|e_alpha|^2) [m/s^2], first order, for the
# paper's error magnitudes (1 mm, 0.01 rad, uniform) and its 1 Hz excitation with gravity along body z.
#   layout-opt pareto problems/pareto/gdop-sensitivity-12.yaml --out results/pareto/gdop-sensitivity-12
name: gdop-sensitivity-12
description: "GDOP vs first-order installation-error RMS, six dual units on the sphere a = 35 mm, model 6"
n: 12
size: 0.035
mount: sphere
units: dual
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/paper-spherical-12.yaml, ../layouts/tetra-triads-12.yaml, ../layouts/wang-edges-12.yaml]
solver: {name: ipopt, starts: 3, seed: 0}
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
pareto: {objectives: [gdop, sensitivity], points: 11, starts: 1, weighted: 2}
