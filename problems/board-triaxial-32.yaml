# Thirty-two triaxial MEMS accelerometers (3 x 3 mm LGA parts, datasheet axes along the part's edges and normal)
# on the top face of the worked example's 80 x 50 mm board, turned in 90-degree steps, footprints 0.5 mm apart and
# 4 mm between centres: the reference use of issue 12 (a MEMS triad board of 8-32 chips). One piece (every chip
# on the top face, every turn the same axis set up to sign and order), 64 position parameters, 1248 constraint rows.
name: board-triaxial-32
description: "32 triaxial chips (3 x 3 mm, 90-degree turns) on the top face of the 80 x 50 mm example board"
n: 96
size: 0.04
mount: plane
units: triaxial
axes: aligned
model: "6"
objective: gdop
min_separation: 0.004
board:
  outline: {polygon: [[-0.04, -0.025], [0.04, -0.025], [0.04, 0.015], [0.03, 0.025], [-0.04, 0.025]]}
  keep_out:
    - {circle: {center: [-0.035, -0.020], radius: 0.002}}
    - {circle: {center: [0.034, 0.019], radius: 0.002}}
    - {rectangle: {center: [0.0, -0.021], size: [0.020, 0.008]}, faces: [top]}
  faces: [top]
  thickness: 0.0016
  part_axes: [[[1, 0, 0], [0, 1, 0], [0, 0, 1]]]
  orientations: [0, 90, 180, 270]
  footprint: [0.003, 0.003]
  clearance: 0.0005
max_pieces: 1
# solver: auto, the default (constraint rows: IPOPT with the exact Hessian).
# Regenerate: layout-opt optimize problems/board-triaxial-32.yaml
solver: {starts: 4, seed: 0}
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
