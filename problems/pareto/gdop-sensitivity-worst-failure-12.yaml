# Three objectives: GDOP, installation-error sensitivity and the worst GDOP after one sensor failure, N = 12
# single accelerometers with tangent axes on the sphere a = 35 mm, model 6 (the paper's error magnitudes and
# excitation, as in gdop-sensitivity-12.yaml). GDOP is minimised over a 3 x 3 grid of bounds on the other
# two; front.png shows sensitivity (x), GDOP (y) and the worst-failure GDOP as colour.
name: gdop-sensitivity-worst-failure-12
description: "GDOP vs sensitivity vs worst single-failure GDOP, N = 12 single tangent axes, a = 35 mm, model 6"
n: 12
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/paper-spherical-12.yaml]
solver: {name: ipopt, starts: 1, seed: 0}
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
pareto: {objectives: [gdop, sensitivity, worst_failure_gdop], points: 9, starts: 0, seed: 0}
