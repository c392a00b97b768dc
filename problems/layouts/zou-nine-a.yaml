# Copied from shared/reference/layouts/ (project reference set); free-text values quoted so the file is valid YAML.
name: zou-nine-a
description: "Nine accelerometers: ring of four stations plus a dual-axis unit on one end face"
source: "seed paper Table II row [15]; NOT the documented geometry: one of several layouts that reproduce the row"
status: guess
size: 0.035   # a [m]: the normalising length of w'GDOP
# indices (6-column, as in the paper's Table II): p''GDOP 1.0000, w'GDOP 1.0408, GDOP 1.6073
accelerometers:
  - {name: A1, position: [0.035, 0, 0], axis: [0, 1, 0]}
  - {name: A2, position: [-0.035, 0, 0], axis: [0, 1, 0]}
  - {name: A3, position: [0, 0.035, 0], axis: [1, 0, 0]}
  - {name: A4, position: [0, -0.035, 0], axis: [1, 0, 0]}
  - {name: A5, position: [-0.035, 0, 0], axis: [0, 0, 1]}
  - {name: A6, position: [0, 0.035, 0], axis: [0, 0, 1]}
  - {name: A7, position: [0, -0.035, 0], axis: [0, 0, 1]}
  - {name: A8, position: [0, 0, -0.035], axis: [1, 0, 0]}
  - {name: A9, position: [0, 0, -0.035], axis: [0, 1, 0]}
