name: atlas-dual-tangent-m9-n10
source: layout-opt atlas, exact enumeration (atlas-dual-tangent-m9-n10)
status: optimised
size: 0.035
units:
- [A1, A2]
- [A3, A4]
- [A5, A6]
- [A7, A8]
- [A9, A10]
accelerometers:
- {name: A1, position: [0.035, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A2, position: [0.035, 0.0, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A3, position: [-0.035, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A4, position: [-0.035, 0.0, 0.0], axis: [0.0, 0.0, -1.0]}
- {name: A5, position: [0.0, 0.035, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A6, position: [0.0, 0.035, 0.0], axis: [1.0, 0.0, 0.0]}
- {name: A7, position: [0.0, -0.035, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A8, position: [0.0, -0.035, 0.0], axis: [-1.0, 0.0, 0.0]}
- {name: A9, position: [0.0, 0.0, 0.035], axis: [1.0, 0.0, 0.0]}
- {name: A10, position: [0.0, 0.0, 0.035], axis: [0.0, 1.0, 0.0]}
