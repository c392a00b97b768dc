name: atlas-stack-free-m6-n12
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-stack-free-m6-n12
status: optimised
size: 0.03
meta:
  board:
    units:
    - level: lower top
    - level: lower top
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
- {name: A1, position: [-0.03, -0.02, -0.01], axis: [-0.852491608788968, 0.496709547939893, 0.162903903973307]}
- {name: A2, position: [0.03, -0.02, -0.01], axis: [0.416914269235169, 0.728456092572443, -0.543630585326279]}
- {name: A3, position: [-0.03, -0.02, -0.01], axis: [0.217198691090031, -0.717353081673123, 0.661988885709459]}
- {name: A4, position: [0.03, 0.02, -0.01], axis: [-0.215954398768186, 0.670852719672222, 0.709450721446567]}
- {name: A5, position: [-0.03, 0.02, -0.01], axis: [-0.350032450058303, 0.405741523338851, 0.84430509896888]}
- {name: A6, position: [0.03, 0.02, -0.01], axis: [-0.73394259695681, -0.0552973151853575, -0.676956772109995]}
- {name: A7, position: [-0.03, 0.02, 0.01], axis: [0.852491608788961, 0.496709547939916, 0.162903903973272]}
- {name: A8, position: [0.03, -0.02, 0.01], axis: [0.733942596956812, -0.0552973151853597, -0.676956772109994]}
- {name: A9, position: [-0.03, 0.02, 0.01], axis: [0.217198691090019, 0.717353081673123, -0.661988885709463]}
- {name: A10, position: [-0.03, -0.02, 0.01], axis: [0.350032450058328, 0.405741523338829, 0.84430509896888]}
- {name: A11, position: [0.03, -0.02, 0.01], axis: [0.215954398768188, 0.670852719672225, 0.709450721446563]}
- {name: A12, position: [0.03, 0.02, 0.01], axis: [-0.416914269235181, 0.728456092572445, -0.543630585326268]}
