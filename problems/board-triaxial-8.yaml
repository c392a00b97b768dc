# Eight triaxial MEMS accelerometers (3 x 3 mm LGA parts, datasheet axes x, y, z along the part's edges and
# normal) on both faces of the worked example's 80 x 50 mm board (1.6 mm thick: faces at z = +-0.8 mm), turned
# in 90-degree steps (a body-aligned triad turned by 90 degrees is the same axis set up to sign and order, so a
# piece is the number of chips on each face). Same outline, holes and connector keep-out as board-single-10.
name: board-triaxial-8
description: "8 triaxial chips (3 x 3 mm, 90-degree turns) on both faces of the 80 x 50 mm example board"
n: 24
size: 0.04
mount: plane
units: triaxial
axes: aligned
model: "6"
objective: gdop
min_separation: 0.005
board:
  outline: {polygon: [[-0.04, -0.025], [0.04, -0.025], [0.04, 0.015], [0.03, 0.025], [-0.04, 0.025]]}
  keep_out:
    - {circle: {center: [-0.035, -0.020], radius: 0.002}}
    - {circle: {center: [0.034, 0.019], radius: 0.002}}
    - {rectangle: {center: [0.0, -0.021], size: [0.020, 0.008]}, faces: [top]}
  faces: [top, bottom]
  thickness: 0.0016
  part_axes: [[[1, 0, 0], [0, 1, 0], [0, 0, 1]]]
  orientations: [0, 90, 180, 270]
  footprint: [0.003, 0.003]
  clearance: 0.0005
max_pieces: 9
# solver: auto, the default (constraint rows: IPOPT with the exact Hessian).
# Regenerate: layout-opt optimize problems/board-triaxial-8.yaml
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
