name: atlas-stack-free-m6-n10
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n10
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
    - level: upper top
    - level: upper top
accelerometers:
- {name: A1, position: [-0.03, 0.02, -0.01], axis: [0.398480026003473, -0.424078180611037, -0.813247419673684]}
- {name: A2, position: [0.03, -0.02, -0.01], axis: [-0.0507168029437276, 0.599946864210596, -0.798430689554854]}
- {name: A3, position: [-0.03, -0.02, -0.01], axis: [0.39848002600347, 0.424078180611039, -0.813247419673684]}
- {name: A4, position: [0.03, 0.02, -0.01], axis: [0.0507168029437276, 0.599946864210596, 0.798430689554854]}
- {name: A5, position: [-0.03, 0.02, 0.01], axis: [-0.871108534487163, -0.253337594926151, -0.420701775775501]}
- {name: A6, position: [-0.03, -0.02, 0.01], axis: [-0.871108534487164, 0.253337594926153, -0.420701775775498]}
- {name: A7, position: [0.03, 0.02, 0.01], axis: [-0.211118475136818, 0.725552972505528, -0.654982345979109]}
- {name: A8, position: [-0.03, -0.02, 0.01], axis: [0.667600446951051, -0.674975141446336, -0.314194528374152]}
- {name: A9, position: [-0.03, 0.02, 0.01], axis: [0.667600446951053, 0.674975141446336, -0.314194528374149]}
- {name: A10, position: [0.03, -0.02, 0.01], axis: [0.211118475136819, 0.725552972505529, 0.654982345979108]}
