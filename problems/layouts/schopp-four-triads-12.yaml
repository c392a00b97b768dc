# Copied from shared/reference/layouts/ (project reference set); free-text values quoted so the file is valid YAML.
name: schopp-four-triads-12
description: "Four triaxial accelerometers: origin and one at distance a on each axis"
source: seed paper Table II row [19]; geometry reconstructed to match its indices
status: reconstruction
size: 0.035   # a [m]: the normalising length of w'GDOP
# indices (6-column, as in the paper's Table II): p''GDOP 0.8660, w'GDOP 1.2247, GDOP 1.7748
units: [[Ox, Oy, Oz], [Px, Py, Pz], [Qx, Qy, Qz], [Rx, Ry, Rz]]   # sensors sharing one part
accelerometers:
  - {name: Ox, position: [0, 0, 0], axis: [1, 0, 0]}
  - {name: Oy, position: [0, 0, 0], axis: [0, 1, 0]}
  - {name: Oz, position: [0, 0, 0], axis: [0, 0, 1]}
  - {name: Px, position: [0.035, 0, 0], axis: [1, 0, 0]}
  - {name: Py, position: [0.035, 0, 0], axis: [0, 1, 0]}
  - {name: Pz, position: [0.035, 0, 0], axis: [0, 0, 1]}
  - {name: Qx, position: [0, 0.035, 0], axis: [1, 0, 0]}
  - {name: Qy, position: [0, 0.035, 0], axis: [0, 1, 0]}
  - {name: Qz, position: [0, 0.035, 0], axis: [0, 0, 1]}
  - {name: Rx, position: [0, 0, 0.035], axis: [1, 0, 0]}
  - {name: Ry, position: [0, 0, 0.035], axis: [0, 1, 0]}
  - {name: Rz, position: [0, 0, 0.035], axis: [0, 0, 1]}
