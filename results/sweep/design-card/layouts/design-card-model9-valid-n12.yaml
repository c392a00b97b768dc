name: design-card-model9-valid-n12
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem design-card-model9-valid-n12
status: optimised
size: 0.035
accelerometers:
- {name: A1, position: [0.0, -0.0247795495548437, -0.0247178867191159], axis: [1.0, 0.0, 0.0]}
- {name: A2, position: [0.0, 0.0247795495546809, 0.0247178867192791], axis: [1.0, 0.0, 0.0]}
- {name: A3, position: [0.0, -0.0247178867191564, 0.0247795495548033], axis: [1.0, 0.0, 0.0]}
- {name: A4, position: [0.0, 0.0247178867192557, -0.0247795495547042], axis: [1.0, 0.0, 0.0]}
- {name: A5, position: [0.034877631381981, 0.0, -0.00292418008724695], axis: [0.0, 1.0, 0.0]}
- {name: A6, position: [-0.0348776313827064, 0.0, 0.00292418007859537], axis: [0.0, 1.0, 0.0]}
- {name: A7, position: [0.00292418007956234, 0.0, 0.0348776313826253], axis: [0.0, 1.0, 0.0]}
- {name: A8, position: [-0.00292418008452881, 0.0, -0.0348776313822089], axis: [0.0, 1.0, 0.0]}
- {name: A9, position: [0.0198991466492408, -0.0287927762230739, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A10, position: [-0.01989914665002, 0.0287927762225353, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A11, position: [0.0287927762238977, 0.0198991466480488, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A12, position: [-0.028792776220823, -0.0198991466524977, 0.0], axis: [0.0, 0.0, 1.0]}
