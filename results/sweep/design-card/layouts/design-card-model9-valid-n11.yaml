name: design-card-model9-valid-n11
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem design-card-model9-valid-n11
status: optimised
size: 0.035
accelerometers:
- {name: A1, position: [0.035, 0.0, 0.0], axis: [0.0, -1.0, 6.8505003941694e-15]}
- {name: A2, position: [-0.035, 0.0, 0.0], axis: [0.0, 1.0, -4.18861135095949e-15]}
- {name: A3, position: [0.0, 0.035, 0.0], axis: [-1.0, 0.0, -2.10463019031087e-16]}
- {name: A4, position: [0.0, -0.035, 0.0], axis: [-4.32318794068342e-15, 0.0, 1.0]}
- {name: A5, position: [0.0, -0.017499999999997, -0.0303108891324571], axis: [1.0, 0.0, 0.0]}
- {name: A6, position: [0.0, -0.0175000000000015, 0.0303108891324545], axis: [1.0, 0.0, 0.0]}
- {name: A7, position: [1.53495249617361e-15, 0.0, -0.035], axis: [0.0, 1.0, 0.0]}
- {name: A8, position: [3.05970774933743e-16, 0.0, 0.035], axis: [0.0, 1.0, 0.0]}
- {name: A9, position: [0.035, -7.6897801863838e-12, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A10, position: [1.63910769841847e-11, 0.035, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A11, position: [-0.035, 1.19873990434058e-11, 0.0], axis: [0.0, 0.0, 1.0]}
