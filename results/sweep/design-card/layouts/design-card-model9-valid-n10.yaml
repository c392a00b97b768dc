name: design-card-model9-valid-n10
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem design-card-model9-valid-n10
status: optimised
size: 0.035
accelerometers:
- {name: A1, position: [0.035, 0.0, 0.0], axis: [0.0, 1.0, 3.11371520864123e-12]}
- {name: A2, position: [-0.035, 0.0, 0.0], axis: [0.0, -1.0, 1.53049044654323e-12]}
- {name: A3, position: [0.0, 0.035, 0.0], axis: [1.26302843990186e-12, 0.0, 1.0]}
- {name: A4, position: [0.0, -0.035, 0.0], axis: [1.0, 0.0, -4.45243081935087e-13]}
- {name: A5, position: [0.0, 0.0, 0.035], axis: [2.08694077755161e-12, 1.0, 0.0]}
- {name: A6, position: [0.0, 0.0175000000004159, 0.0303108891322152], axis: [1.0, 0.0, 0.0]}
- {name: A7, position: [0.0, 0.017499999999015, -0.0303108891330241], axis: [1.0, 0.0, 0.0]}
- {name: A8, position: [-7.64191857711526e-12, 0.0, -0.035], axis: [0.0, 1.0, 0.0]}
- {name: A9, position: [-0.030310889133152, -0.0174999999987934, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A10, position: [0.0303108891317004, -0.0175000000013076, 0.0], axis: [0.0, 0.0, 1.0]}
