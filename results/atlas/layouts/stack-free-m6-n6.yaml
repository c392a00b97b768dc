name: atlas-stack-free-m6-n6
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-stack-free-m6-n6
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
accelerometers:
- {name: A1, position: [0.03, 0.02, -0.01], axis: [0.365387728690784, -0.436503125049975, -0.822165937961307]}
- {name: A2, position: [-0.03, 0.02, -0.01], axis: [-0.668761756943047, -0.742931969559412, -0.0284570036550163]}
- {name: A3, position: [0.03, -0.02, -0.01], axis: [-0.505945351610817, 0.468631914333711, -0.724157047919392]}
- {name: A4, position: [-0.03, -0.02, 0.01], axis: [-0.365387728690784, 0.436503125049975, 0.822165937961308]}
- {name: A5, position: [0.03, -0.02, 0.01], axis: [-0.668761756943048, -0.742931969559412, -0.0284570036550157]}
- {name: A6, position: [-0.03, 0.02, 0.01], axis: [-0.505945351610817, 0.468631914333711, -0.724157047919392]}
