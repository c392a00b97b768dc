name: atlas-board-triad-m6-n9
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-board-triad-m6-n9
status: optimised
size: 0.04
units:
- [A1, A2, A3]
- [A4, A5, A6]
- [A7, A8, A9]
accelerometers:
- {name: A1, position: [-0.04, 0.025, 0.0], axis: [1.0, 0.0, 0.0]}
- {name: A2, position: [-0.04, 0.025, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A3, position: [-0.04, 0.025, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A4, position: [0.04, 0.025, 0.0], axis: [1.0, 0.0, 0.0]}
- {name: A5, position: [0.04, 0.025, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A6, position: [0.04, 0.025, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A7, position: [-5.01446126468567e-22, -0.025, 0.0], axis: [1.0, 0.0, 0.0]}
- {name: A8, position: [-5.01446126468567e-22, -0.025, 0.0], axis: [0.0, 1.0, 0.0]}
- {name: A9, position: [-5.01446126468567e-22, -0.025, 0.0], axis: [0.0, 0.0, 1.0]}
