name: atlas-dual-tangent-m9-n18
source: layout-opt atlas, exact enumeration (atlas-dual-tangent-m9-n18)
status: optimised
size: 0.035
units:
- [A1, A2]
- [A3, A4]
- [A5, A6]
- [A7, A8]
- [A9, A10]
- [A11, A12]
- [A13, A14]
- [A15, A16]
- [A17, A18]
accelerometers:
- {name: A1, position: [0.035, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A2, position: [0.035, 0.0, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A3, position: [0.035, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A4, position: [0.035, 0.0, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A5, position: [-0.035, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A6, position: [-0.035, 0.0, 0.0], axis: [0.0, 0.0, -1.0]}
- {name: A7, position: [-0.035, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A8, position: [-0.035, 0.0, 0.0], axis: [0.0, 0.0, -1.0]}
- {name: A9, position: [0.0, 0.035, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A10, position: [0.0, 0.035, 0.0], axis: [1.0, 0.0, 0.0]}
- {name: A11, position: [0.0, 0.035, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A12, position: [0.0, 0.035, 0.0], axis: [1.0, 0.0, 0.0]}
- {name: A13, position: [0.0, -0.035, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A14, position: [0.0, -0.035, 0.0], axis: [-1.0, 0.0, 0.0]}
- {name: A15, position: [0.0, 0.0, 0.035], axis: [1.0, 0.0, 0.0]}
- {name: A16, position: [0.0, 0.0, 0.035], axis: [0.0, 1.0, 0.0]}
- {name: A17, position: [0.0, 0.0, -0.035], axis: [1.0, 0.0, 0.0]}
- {name: A18, position: [0.0, 0.0, -0.035], axis: [0.0, -1.0, 0.0]}
