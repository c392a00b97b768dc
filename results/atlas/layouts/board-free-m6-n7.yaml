name: atlas-board-free-m6-n7
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-board-free-m6-n7
status: optimised
size: 0.04
accelerometers:
- {name: A1, position: [0.04, -0.025, 0.0], axis: [0.711795103479422, 0.304984585001876, -0.632718052195409]}
- {name: A2, position: [-0.04, -0.025, 0.0], axis: [7.7285986301402e-10, -5.65038469747793e-11, 1.0]}
- {name: A3, position: [0.04, 0.025, 0.0], axis: [-0.568715895951512, 0.509254204408716, -0.645927538493378]}
- {name: A4, position: [-0.04, 0.025, 0.0], axis: [-0.133953619490511, -0.742734748623173, 0.656049937895785]}
- {name: A5, position: [0.04, -0.025, 0.0], axis: [-0.711795105151388, -0.304984586394301, -0.6327180496433]}
- {name: A6, position: [-0.04, 0.025, 0.0], axis: [-0.133953618355586, -0.74273474849386, -0.656049938273915]}
- {name: A7, position: [0.04, 0.025, 0.0], axis: [0.568715897113804, -0.509254206358908, -0.645927535932476]}
