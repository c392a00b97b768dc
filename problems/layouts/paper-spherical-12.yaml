# Copied from shared/reference/layouts/ (project reference set); free-text values quoted so the file is valid YAML.
name: paper-spherical-12
description: Twelve-accelerometer spherical arrangement (six dual-axis units at the cube face centres)
source: seed paper, Table I
status: documented
size: 0.035   # a [m]: the normalising length of w'GDOP
# indices (6-column, as in the paper's Table II): p''GDOP 0.8660, w'GDOP 0.8660, GDOP 1.2247
units: [[A1, A2], [A3, A4], [A5, A6], [A7, A8], [A9, A10], [A11, A12]]   # sensors sharing one part
accelerometers:
  - {name: A1, position: [0.035, 0, 0], axis: [0, 0, 1]}
  - {name: A2, position: [0.035, 0, 0], axis: [0, 1, 0]}
  - {name: A3, position: [0, 0, -0.035], axis: [1, 0, 0]}
  - {name: A4, position: [0, 0, -0.035], axis: [0, 1, 0]}
  - {name: A5, position: [-0.035, 0, 0], axis: [0, 0, 1]}
  - {name: A6, position: [-0.035, 0, 0], axis: [0, 1, 0]}
  - {name: A7, position: [0, 0.035, 0], axis: [0, 0, 1]}
  - {name: A8, position: [0, 0.035, 0], axis: [-1, 0, 0]}
  - {name: A9, position: [0, 0, 0.035], axis: [0, 1, 0]}
  - {name: A10, position: [0, 0, 0.035], axis: [1, 0, 0]}
  - {name: A11, position: [0, -0.035, 0], axis: [0, 0, 1]}
  - {name: A12, position: [0, -0.035, 0], axis: [-1, 0, 0]}
