# Copied from shared/reference/layouts/ (project reference set); free-text values quoted so the file is valid YAML.
name: wang-edges-12
description: Twelve accelerometers at the cube edge midpoints, each along its edge; a is the full cube side
source: "seed paper Table II row [20]; NOT the documented geometry: one of three layouts that reproduce the row"
status: guess
size: 0.035   # a [m]: the normalising length of w'GDOP
# indices (6-column, as in the paper's Table II): p''GDOP 0.8660, w'GDOP 1.2247, GDOP 1.5000
accelerometers:
  - {name: E1, position: [0, 0.0175, 0.0175], axis: [1, 0, 0]}
  - {name: E2, position: [0, 0.0175, -0.0175], axis: [1, 0, 0]}
  - {name: E3, position: [0, -0.0175, 0.0175], axis: [1, 0, 0]}
  - {name: E4, position: [0, -0.0175, -0.0175], axis: [1, 0, 0]}
  - {name: E5, position: [0.0175, 0, 0.0175], axis: [0, 1, 0]}
  - {name: E6, position: [0.0175, 0, -0.0175], axis: [0, 1, 0]}
  - {name: E7, position: [-0.0175, 0, 0.0175], axis: [0, 1, 0]}
  - {name: E8, position: [-0.0175, 0, -0.0175], axis: [0, 1, 0]}
  - {name: E9, position: [0.0175, 0.0175, 0], axis: [0, 0, 1]}
  - {name: E10, position: [0.0175, -0.0175, 0], axis: [0, 0, 1]}
  - {name: E11, position: [-0.0175, 0.0175, 0], axis: [0, 0, 1]}
  - {name: E12, position: [-0.0175, -0.0175, 0], axis: [0, 0, 1]}
