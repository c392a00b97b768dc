name: board-single-10
description: best of 6 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem board-single-10
status: optimised
size: 0.04
meta:
  board:
    units:
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 90.0
    - level: top
      part: 0
      orientation_deg: 90.0
    - level: top
      part: 0
      orientation_deg: 90.0
    - level: top
      part: 1
      orientation_deg: 0.0
    - level: top
      part: 1
      orientation_deg: 0.0
    - level: top
      part: 1
      orientation_deg: 0.0
    - level: top
      part: 1
      orientation_deg: 0.0
    - level: top
      part: 1
      orientation_deg: 0.0
design_model: '6'
accelerometers:
- {name: A1, position: [-0.0124481429927544, 0.0225, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A2, position: [0.0196919302697131, -0.0225, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A3, position: [-0.0375, 0.00835237066021054, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A4, position: [-0.0375, -0.00842404050592279, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A5, position: [0.0375, -0.00427462025226935, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A6, position: [-0.0375, 0.0225, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A7, position: [-0.0300000003982519, -0.0225, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A8, position: [0.0375, -0.0225, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A9, position: [0.0275000001662792, 0.0225, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A10, position: [0.0195000011619898, 0.0225, 0.0008], axis: [0.0, 0.0, 1.0]}
