name: atlas-stack-free-m6-n11
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-stack-free-m6-n11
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
accelerometers:
- {name: A1, position: [0.03, 0.02, -0.01], axis: [0.258101289054603, -0.702678459223248, -0.66304351858079]}
- {name: A2, position: [-0.03, -0.02, -0.01], axis: [-0.863240601303567, 0.27317208896974, 0.424491076548099]}
- {name: A3, position: [-0.03, 0.02, -0.01], axis: [0.854305348536391, 0.258982022860942, -0.450655836861091]}
- {name: A4, position: [0.03, -0.02, -0.01], axis: [0.0735817297502115, -0.729875055829644, 0.679608808009903]}
- {name: A5, position: [-0.03, 0.02, -0.01], axis: [-0.685217108308858, -0.63867564419629, -0.350101322464371]}
- {name: A6, position: [-0.03, -0.02, -0.01], axis: [0.462087190957795, -0.741029238879754, 0.48718692006049]}
- {name: A7, position: [-0.03, 0.02, 0.01], axis: [0.395677872389808, -0.384699844241347, 0.833933481245212]}
- {name: A8, position: [0.03, -0.02, 0.01], axis: [-0.490234531290182, 0.397856374018725, 0.775487208136516]}
- {name: A9, position: [-0.03, -0.02, 0.01], axis: [0.183940184598933, 0.565114437525217, 0.804246032623269]}
- {name: A10, position: [0.03, -0.02, 0.01], axis: [-0.630120723510069, -0.710023356100562, -0.314348067585665]}
- {name: A11, position: [0.03, 0.02, 0.01], axis: [-0.0274019228015691, 0.501933443117145, -0.864472066238895]}
