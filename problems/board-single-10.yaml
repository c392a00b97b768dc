# The worked board example (README "Boards"): ten single-axis MEMS parts on an 80 x 50 mm board with one chamfered
# corner, two mounting holes, a connector keep-out along the lower edge, 5 x 5 mm footprints and 8 mm between part
# centres. Each part is an in-plane x-axis part or a z-axis part (its axis in the part's own frame, as the
# datasheet gives it), placed on the top face and turned in 90-degree steps: a part's axis on the board is then
# along x, y or z (0/180 and 90/270 deg give the same axis up to sign), so a piece is a count of x-, y- and z-
# pointing parts. Board coordinates in metres, origin at the board's centre (the body's reference point).
name: board-single-10
description: "10 single-axis parts (x-axis or z-axis, 90-degree turns) on a 80 x 50 mm board with holes and a keep-out"
n: 10
size: 0.04            # a [m]: the normalising length (half the board's length)
mount: plane
units: single
axes: free            # the axes are the parts' datasheet axes in one of the orientations (board.part_axes)
model: "6"
objective: gdop
min_separation: 0.008  # [m] between part centres
board:
  outline: {polygon: [[-0.04, -0.025], [0.04, -0.025], [0.04, 0.015], [0.03, 0.025], [-0.04, 0.025]]}
  keep_out:
    - {circle: {center: [-0.035, -0.020], radius: 0.002}}     # mounting hole (M3 pad), both faces
    - {circle: {center: [0.034, 0.019], radius: 0.002}}       # mounting hole next to the chamfer
    - {rectangle: {center: [0.0, -0.021], size: [0.020, 0.008]}, faces: [top]}   # connector on the lower edge
  faces: [top]
  thickness: 0.0016
  part_axes: [[1, 0, 0], [0, 0, 1]]   # an x-axis part or a z-axis part (part frame)
  orientations: [0, 90, 180, 270]
  footprint: [0.005, 0.005]
  clearance: 0.0005
max_pieces: 10
# solver: auto, the default (constraint rows: IPOPT with the exact Hessian).
# Regenerate: layout-opt optimize problems/board-single-10.yaml
solver: {starts: 6, seed: 0}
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
