name: atlas-stack-free-m6-n8
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-stack-free-m6-n8
status: optimised
size: 0.03
meta:
  board:
    units:
    - level: lower top
    - level: lower top
    - level: lower top
    - level: lower top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
accelerometers:
- {name: A1, position: [-0.03, -0.02, -0.01], axis: [0.805184899675183, -0.201518986239493, -0.557734144122514]}
- {name: A2, position: [-0.03, 0.02, -0.01], axis: [0.20667885140502, 0.792743218869461, 0.573447505285695]}
- {name: A3, position: [0.03, 0.02, -0.01], axis: [0.805184899675316, -0.201518986239626, 0.557734144122274]}
- {name: A4, position: [0.03, -0.02, -0.01], axis: [0.20667885140499, 0.792743218869494, -0.573447505285661]}
- {name: A5, position: [0.03, -0.02, 0.01], axis: [0.114598451936213, 0.752305376014775, 0.648771004309758]}
- {name: A6, position: [-0.03, 0.02, 0.01], axis: [0.114598451936167, 0.752305376014827, -0.648771004309705]}
- {name: A7, position: [0.03, 0.02, 0.01], axis: [0.660931436193881, -0.0875801291867986, -0.745318292826841]}
- {name: A8, position: [-0.03, -0.02, 0.01], axis: [0.660931436194097, -0.0875801291869283, 0.745318292826635]}
