# Copied from shared/reference/layouts/ (project reference set); free-text values quoted so the file is valid YAML.
name: chen-cube-6
description: Six accelerometers at the cube face centres along face diagonals (Chen, Lee, DeBra 1994)
source: seed paper Table II row [13]; geometry reconstructed to match its indices
status: reconstruction
size: 0.035   # a [m]: the normalising length of w'GDOP
# indices (6-column, as in the paper's Table II): p''GDOP 1.2247, w'GDOP 1.2247, GDOP 1.7321
accelerometers:
  - {name: A1, position: [0.035, 0, 0], axis: [0, 0.707106781187, 0.707106781187]}
  - {name: A2, position: [0, 0.035, 0], axis: [0.707106781187, 0, 0.707106781187]}
  - {name: A3, position: [0, 0, 0.035], axis: [0.707106781187, 0.707106781187, 0]}
  - {name: A4, position: [-0.035, 0, 0], axis: [0, 0.707106781187, -0.707106781187]}
  - {name: A5, position: [0, -0.035, 0], axis: [0.707106781187, 0, -0.707106781187]}
  - {name: A6, position: [0, 0, -0.035], axis: [0.707106781187, -0.707106781187, 0]}
