name: atlas-stack-free-m6-n21
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n21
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
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
accelerometers:
- {name: A1, position: [0.03, 0.02, -0.01], axis: [0.176760774440503, 0.57210998065202, 0.800903114401198]}
- {name: A2, position: [-0.03, 0.02, -0.01], axis: [0.734779143457312, -0.0444969906837802, -0.676845350253828]}
- {name: A3, position: [0.03, -0.02, -0.01], axis: [-0.105839957324669, 0.575803890903408, -0.810708198215615]}
- {name: A4, position: [0.03, -0.02, -0.01], axis: [0.105839957132831, -0.575803891005228, 0.810708198168342]}
- {name: A5, position: [-0.03, -0.02, -0.01], axis: [0.0668792034195145, -0.646076903336107, 0.760336640657017]}
- {name: A6, position: [-0.03, 0.02, -0.01], axis: [-0.864622530742949, -0.273841545983881, 0.421234717259648]}
- {name: A7, position: [-0.03, -0.02, -0.01], axis: [-0.0668792059665429, 0.646076904302536, -0.760336639611782]}
- {name: A8, position: [0.03, 0.02, -0.01], axis: [0.176760762285331, 0.572109987867061, 0.800903111929939]}
- {name: A9, position: [-0.03, 0.02, -0.01], axis: [0.103116810852018, -0.608026395127356, -0.787191734044598]}
- {name: A10, position: [-0.03, -0.02, 0.01], axis: [-0.649842251388309, 0.696844656076721, 0.303500533126203]}
- {name: A11, position: [0.03, -0.02, 0.01], axis: [0.714074534554075, 0.665985973653798, 0.215778224104713]}
- {name: A12, position: [0.03, 0.02, 0.01], axis: [0.86903578667095, -0.356240203349337, -0.343321597052712]}
- {name: A13, position: [0.03, -0.02, 0.01], axis: [-0.0577543898445333, -0.613097110157609, -0.787893624780703]}
- {name: A14, position: [0.03, 0.02, 0.01], axis: [-0.415060244094428, 0.740888057186471, -0.528024507471699]}
- {name: A15, position: [-0.03, 0.02, 0.01], axis: [0.65042763614802, -0.155110156242603, 0.743562189440328]}
- {name: A16, position: [0.03, -0.02, 0.01], axis: [-0.770976953751905, -0.627773500153485, -0.107214594568443]}
- {name: A17, position: [0.03, 0.02, 0.01], axis: [0.208965824822596, 0.526136082788881, -0.824326456231865]}
- {name: A18, position: [-0.03, -0.02, 0.01], axis: [0.155101648740366, -0.666636822465243, -0.729067092585768]}
- {name: A19, position: [-0.03, 0.02, 0.01], axis: [0.692314794856377, 0.690880066091244, -0.208290564118329]}
- {name: A20, position: [-0.03, 0.02, 0.01], axis: [0.765970770624355, 0.0168267985115538, 0.642655146560722]}
- {name: A21, position: [-0.03, -0.02, 0.01], axis: [0.658803450715827, -0.693750266995332, -0.291013024397232]}
