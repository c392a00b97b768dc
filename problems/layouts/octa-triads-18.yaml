# Copied from shared/reference/layouts/ (project reference set); free-text values quoted so the file is valid YAML.
name: octa-triads-18
description: Six triaxial accelerometers at the vertices of an octahedron of radius a
source: isotropic triad array (spherical 2-design)
status: derived
size: 0.035   # a [m]: the normalising length of w'GDOP
# indices (6-column, as in the paper's Table II): p''GDOP 0.7071, w'GDOP 0.8660, GDOP 1.1180
units: [[T1x, T1y, T1z], [T2x, T2y, T2z], [T3x, T3y, T3z], [T4x, T4y, T4z], [T5x, T5y, T5z], [T6x, T6y, T6z]]   # sensors sharing one part
accelerometers:
  - {name: T1x, position: [0.035, 0, 0], axis: [1, 0, 0]}
  - {name: T1y, position: [0.035, 0, 0], axis: [0, 1, 0]}
  - {name: T1z, position: [0.035, 0, 0], axis: [0, 0, 1]}
  - {name: T2x, position: [-0.035, 0, 0], axis: [1, 0, 0]}
  - {name: T2y, position: [-0.035, 0, 0], axis: [0, 1, 0]}
  - {name: T2z, position: [-0.035, 0, 0], axis: [0, 0, 1]}
  - {name: T3x, position: [0, 0.035, 0], axis: [1, 0, 0]}
  - {name: T3y, position: [0, 0.035, 0], axis: [0, 1, 0]}
  - {name: T3z, position: [0, 0.035, 0], axis: [0, 0, 1]}
  - {name: T4x, position: [0, -0.035, 0], axis: [1, 0, 0]}
  - {name: T4y, position: [0, -0.035, 0], axis: [0, 1, 0]}
  - {name: T4z, position: [0, -0.035, 0], axis: [0, 0, 1]}
  - {name: T5x, position: [0, 0, 0.035], axis: [1, 0, 0]}
  - {name: T5y, position: [0, 0, 0.035], axis: [0, 1, 0]}
  - {name: T5z, position: [0, 0, 0.035], axis: [0, 0, 1]}
  - {name: T6x, position: [0, 0, -0.035], axis: [1, 0, 0]}
  - {name: T6y, position: [0, 0, -0.035], axis: [0, 1, 0]}
  - {name: T6z, position: [0, 0, -0.035], axis: [0, 0, 1]}
