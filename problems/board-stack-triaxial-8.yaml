# The two-board stack: eight triaxial chips (3 x 3 mm) on the top faces of two identical 60 x 40 mm boards whose
# mid-planes are 20 mm apart (mount: stack, spacing: 0.02), each board with two mounting holes. The second board
# adds out-of-plane lever arms (z = -9.2 mm and +10.8 mm), which a single board lacks: compare its bound and
# optimum with the single board's in the result's notes. A piece is the number of chips on each board.
name: board-stack-triaxial-8
description: "8 triaxial chips on two stacked 60 x 40 mm boards 20 mm apart, 90-degree turns, model 6"
n: 24
size: 0.03
mount: stack
spacing: 0.02
units: triaxial
axes: aligned
model: "6"
objective: gdop
min_separation: 0.005
board:
  outline: {rectangle: {center: [0, 0], size: [0.06, 0.04]}}
  keep_out:
    - {circle: {center: [-0.026, -0.016], radius: 0.002}}
    - {circle: {center: [0.026, 0.016], radius: 0.002}}
  faces: [top]
  thickness: 0.0016
  part_axes: [[[1, 0, 0], [0, 1, 0], [0, 0, 1]]]
  orientations: [0, 90, 180, 270]
  footprint: [0.003, 0.003]
  clearance: 0.0005
max_pieces: 9
# solver: auto, the default (constraint rows: IPOPT with the exact Hessian).
# Regenerate: layout-opt optimize problems/board-stack-triaxial-8.yaml
solver: {starts: 8, seed: 0}
sensitivity:                 # `layout-opt sensitivity LAYOUT --problem THIS`: placement and alignment errors
  model: "6"
  position_error: 0.0001     # [m] pick-and-place, each component
  axis_error: 0.01           # [rad] part rotation and tilt on its pads
  distribution: uniform
  samples: 2000
  seed: 0
  excitation:
    - sinusoid: {frequency: 1.0, linear_amplitude: [0.1, 0.5, 0.2], angular_acceleration_amplitude: [10, 5, 5],
                 initial_angular_velocity: [0, 0, 0], steps: 100}
