name: atlas-stack-free-m6-n17
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n17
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
accelerometers:
- {name: A1, position: [-0.03, -0.02, -0.01], axis: [-0.87113812535587, 0.40709616521734, 0.274574359357892]}
- {name: A2, position: [-0.03, -0.02, -0.01], axis: [0.419187325808887, 0.398464264099636, -0.815786869296589]}
- {name: A3, position: [0.03, -0.02, -0.01], axis: [0.459591866493155, 0.751199041050248, -0.473788261756796]}
- {name: A4, position: [-0.03, 0.02, -0.01], axis: [-0.636732778019572, -0.700736213259751, -0.321776519997753]}
- {name: A5, position: [-0.03, 0.02, -0.01], axis: [-0.200153478462918, -0.678312911349722, -0.706986689659331]}
- {name: A6, position: [0.03, 0.02, -0.01], axis: [-0.129695320639585, -0.554654112454587, -0.821911150515315]}
- {name: A7, position: [0.03, -0.02, -0.01], axis: [0.483408233474946, -0.325711756739941, 0.812544356530777]}
- {name: A8, position: [0.03, 0.02, -0.01], axis: [-0.542509167053245, 0.721745176185979, 0.429846140282153]}
- {name: A9, position: [-0.03, -0.02, -0.01], axis: [-0.862164836647342, 0.465678402972314, 0.199538015059829]}
- {name: A10, position: [-0.03, 0.02, 0.01], axis: [-0.298680263323724, -0.704567222016043, 0.643719760424881]}
- {name: A11, position: [0.03, -0.02, 0.01], axis: [0.655154908380295, -0.143522960101828, -0.741736614944157]}
- {name: A12, position: [0.03, -0.02, 0.01], axis: [0.0459074424795532, 0.669005237540674, 0.741838593541839]}
- {name: A13, position: [0.03, 0.02, 0.01], axis: [-0.0295867100260517, 0.62804998576725, -0.777610340702586]}
- {name: A14, position: [-0.03, 0.02, 0.01], axis: [-0.298680262633557, -0.704567221876917, 0.64371976089739]}
- {name: A15, position: [-0.03, -0.02, 0.01], axis: [-0.645427112075772, -0.178740223356509, -0.742614149846334]}
- {name: A16, position: [-0.03, -0.02, 0.01], axis: [0.645427112220472, 0.178740223174442, 0.742614149764393]}
- {name: A17, position: [0.03, 0.02, 0.01], axis: [-0.632592084188068, 0.702117157160474, -0.326892570492953]}
