# A constructed saddle for the verifier's tests and table (not a design from the literature): four
# body-aligned triads at the equatorial face points +-x, +-y of the sphere a = 35 mm. The signed
# permutations fixing the square (D4h) leave no invariant tangent vector at any of its points, so the
# gradient vanishes by symmetry; lifting two opposite triads towards +z and the other two towards -z
# (towards the regular tetrahedron) lowers GDOP at second order: a saddle.
name: square-triads-12
description: "four body-aligned triads at +-x, +-y (constructed saddle of triaxial-12)"
source: constructed for layout-opt verify (symmetric critical point that is not a minimum)
status: derived   # constructed here (see the header)
size: 0.035
accelerometers:
  - {name: A1, position: [0.035, 0, 0], axis: [1, 0, 0]}
  - {name: A2, position: [0.035, 0, 0], axis: [0, 1, 0]}
  - {name: A3, position: [0.035, 0, 0], axis: [0, 0, 1]}
  - {name: A4, position: [0, 0.035, 0], axis: [1, 0, 0]}
  - {name: A5, position: [0, 0.035, 0], axis: [0, 1, 0]}
  - {name: A6, position: [0, 0.035, 0], axis: [0, 0, 1]}
  - {name: A7, position: [-0.035, 0, 0], axis: [1, 0, 0]}
  - {name: A8, position: [-0.035, 0, 0], axis: [0, 1, 0]}
  - {name: A9, position: [-0.035, 0, 0], axis: [0, 0, 1]}
  - {name: A10, position: [0, -0.035, 0], axis: [1, 0, 0]}
  - {name: A11, position: [0, -0.035, 0], axis: [0, 1, 0]}
  - {name: A12, position: [0, -0.035, 0], axis: [0, 0, 1]}
