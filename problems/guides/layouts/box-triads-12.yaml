# Guide example (docs/guides/evaluate.md): a layout "you have". Four triaxial MEMS accelerometers
# mounted inside a 40 x 30 x 20 mm box, at four alternating corners (a tetrahedron), each chip
# aligned with the box axes. a = 20 mm is the box's half-length. Positions in metres.
name: box-triads-12
description: "four body-aligned triaxial accelerometers at alternating corners of a 40 x 30 x 20 mm box"
source: "layout-opt user guide example (constructed, not from the literature)"
status: derived
size: 0.020          # a [m]: the normalising length of w'GDOP (here the box half-length)
units: [[T1x, T1y, T1z], [T2x, T2y, T2z], [T3x, T3y, T3z], [T4x, T4y, T4z]]
accelerometers:
  - {name: T1x, position: [0.020, 0.015, 0.010], axis: [1, 0, 0]}
  - {name: T1y, position: [0.020, 0.015, 0.010], axis: [0, 1, 0]}
  - {name: T1z, position: [0.020, 0.015, 0.010], axis: [0, 0, 1]}
  - {name: T2x, position: [0.020, -0.015, -0.010], axis: [1, 0, 0]}
  - {name: T2y, position: [0.020, -0.015, -0.010], axis: [0, 1, 0]}
  - {name: T2z, position: [0.020, -0.015, -0.010], axis: [0, 0, 1]}
  - {name: T3x, position: [-0.020, 0.015, -0.010], axis: [1, 0, 0]}
  - {name: T3y, position: [-0.020, 0.015, -0.010], axis: [0, 1, 0]}
  - {name: T3z, position: [-0.020, 0.015, -0.010], axis: [0, 0, 1]}
  - {name: T4x, position: [-0.020, -0.015, 0.010], axis: [1, 0, 0]}
  - {name: T4y, position: [-0.020, -0.015, 0.010], axis: [0, 1, 0]}
  - {name: T4z, position: [-0.020, -0.015, 0.010], axis: [0, 0, 1]}
