name: atlas-board-free-m6-n6
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-board-free-m6-n6
status: optimised
size: 0.04
accelerometers:
- {name: A1, position: [0.04, -0.025, 0.0], axis: [0.469453114733418, 0.124611523645553, -0.874119981033397]}
- {name: A2, position: [-0.04, 0.025, 0.0], axis: [-0.469453114733418, -0.124611523645553, 0.874119981033397]}
- {name: A3, position: [0.04, 0.025, 0.0], axis: [-0.180993258150802, -0.77941979069514, -0.599788488032824]}
- {name: A4, position: [0.04, 0.025, 0.0], axis: [-0.668563868937476, 0.483271202257661, -0.565217921000199]}
- {name: A5, position: [-0.04, -0.025, 0.0], axis: [-0.668563868937477, 0.48327120225766, -0.5652179210002]}
- {name: A6, position: [-0.04, -0.025, 0.0], axis: [0.180993258150801, 0.779419790695141, 0.599788488032823]}
