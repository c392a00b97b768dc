name: atlas-model9-valid-n9
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-model9-valid-n9
status: optimised
size: 0.035
accelerometers:
- {name: A1, position: [0.0, -0.0123406542732355, -0.0327522251474381], axis: [1.0, 0.0, 0.0]}
- {name: A2, position: [0.0, 0.0345345861447271, 0.00568879247401604], axis: [1.0, 0.0, 0.0]}
- {name: A3, position: [0.0, -0.0221939318715328, 0.0270634326736606], axis: [1.0, 0.0, 0.0]}
- {name: A4, position: [-0.0117240125033228, 0.0, 0.0329779855482704], axis: [0.0, 1.0, 0.0]}
- {name: A5, position: [-0.0226977669990747, 0.0, -0.0266422854360454], axis: [0.0, 1.0, 0.0]}
- {name: A6, position: [0.0344217795020295, 0.0, -0.00633570011235254], axis: [0.0, 1.0, 0.0]}
- {name: A7, position: [-0.0334901540381518, -0.0101690502260962, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A8, position: [0.00793842119245184, 0.034087849286384, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A9, position: [0.0255517328474319, -0.023918799060435, 0.0], axis: [0.0, 0.0, 1.0]}
