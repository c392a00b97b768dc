name: atlas-stack-free-m6-n7
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n7
status: optimised
size: 0.03
meta:
  board:
    units:
    - level: lower top
    - level: lower top
    - level: lower top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
accelerometers:
- {name: A1, position: [-0.03, -0.02, -0.01], axis: [0.84507831811621, -0.0717046304258884, -0.529812308487981]}
- {name: A2, position: [-0.03, 0.02, -0.01], axis: [0.332868074019706, 0.734974483064632, 0.590771829509742]}
- {name: A3, position: [0.03, 0.02, -0.01], axis: [0.27363737765237, -0.868613516896137, -0.413077648653203]}
- {name: A4, position: [-0.03, -0.02, 0.01], axis: [0.778170770901962, -0.114027862606779, 0.617614683976326]}
- {name: A5, position: [0.03, 0.02, 0.01], axis: [0.23584251201752, -0.688317106344484, 0.68600136343802]}
- {name: A6, position: [0.03, -0.02, 0.01], axis: [-0.113669819640247, 0.201444357870543, 0.972881977829314]}
- {name: A7, position: [-0.03, 0.02, 0.01], axis: [0.469976749803972, 0.708703165179857, -0.526176470689964]}
