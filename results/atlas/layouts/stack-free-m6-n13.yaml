name: atlas-stack-free-m6-n13
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem atlas-stack-free-m6-n13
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
    - level: upper top
accelerometers:
- {name: A1, position: [0.03, 0.02, -0.01], axis: [-0.839228514867263, 0.112895565282698, -0.531930532281413]}
- {name: A2, position: [0.03, -0.02, -0.01], axis: [0.152286451126807, 0.645167622150245, -0.748710609068819]}
- {name: A3, position: [0.03, 0.02, -0.01], axis: [0.204348349621572, 0.616759164514919, 0.760164380245351]}
- {name: A4, position: [-0.03, -0.02, -0.01], axis: [0.0912182482469815, 0.558034527185554, -0.824788880657073]}
- {name: A5, position: [-0.03, 0.02, -0.01], axis: [0.166275381142689, -0.580535796934827, -0.797076336434032]}
- {name: A6, position: [-0.03, -0.02, -0.01], axis: [-0.778447118801231, 0.621549194554041, -0.0877307356590912]}
- {name: A7, position: [0.03, -0.02, 0.01], axis: [0.849930144083998, 0.502339041679931, -0.158978732481556]}
- {name: A8, position: [0.03, 0.02, 0.01], axis: [0.654002815724134, -0.718270962977671, 0.237417650498091]}
- {name: A9, position: [-0.03, 0.02, 0.01], axis: [-0.286208996057303, 0.454764375039965, -0.843370484289307]}
- {name: A10, position: [0.03, 0.02, 0.01], axis: [-0.759211790538214, -0.0580426968230613, 0.648250339339106]}
- {name: A11, position: [-0.03, -0.02, 0.01], axis: [0.0622487307450541, -0.624091694132613, -0.778867545116186]}
- {name: A12, position: [0.03, -0.02, 0.01], axis: [-0.142181483815943, -0.621255273756964, -0.770601265564141]}
- {name: A13, position: [-0.03, 0.02, 0.01], axis: [-0.614227195008465, -0.733742426256785, 0.290425558143287]}
