name: atlas-stack-free-m6-n19
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n19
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
- {name: A1, position: [-0.03, -0.02, -0.01], axis: [0.692784354773605, -0.674420704345611, 0.255355734869789]}
- {name: A2, position: [-0.03, 0.02, -0.01], axis: [-0.836617552331836, -0.537375885424005, 0.106293127223981]}
- {name: A3, position: [-0.03, -0.02, -0.01], axis: [-0.689644910985234, -0.0791161631438226, 0.719812843370809]}
- {name: A4, position: [-0.03, 0.02, -0.01], axis: [-0.83003169641978, -0.551420560377554, 0.0835628418102596]}
- {name: A5, position: [0.03, 0.02, -0.01], axis: [0.812789819997797, -0.0989544928796104, 0.574091209518913]}
- {name: A6, position: [0.03, 0.02, -0.01], axis: [0.691990760441806, -0.694076655733683, -0.198510411386198]}
- {name: A7, position: [-0.03, 0.02, -0.01], axis: [-0.0022940405236373, 0.639796713015296, 0.768540762349597]}
- {name: A8, position: [0.03, -0.02, -0.01], axis: [0.446485515790953, 0.715971639141167, -0.536689198824047]}
- {name: A9, position: [0.03, 0.02, -0.01], axis: [-0.0828584454095992, 0.695403060630278, 0.71382705278684]}
- {name: A10, position: [-0.03, -0.02, -0.01], axis: [0.704598030585901, -0.66872167697996, 0.237387729319735]}
- {name: A11, position: [0.03, -0.02, -0.01], axis: [-0.199124431830796, -0.668528324689157, 0.716532860193008]}
- {name: A12, position: [0.03, -0.02, 0.01], axis: [0.159438608122106, 0.665010806084617, 0.729616308775217]}
- {name: A13, position: [-0.03, 0.02, 0.01], axis: [0.365117685246124, -0.436926651013056, 0.822060932994038]}
- {name: A14, position: [-0.03, 0.02, 0.01], axis: [0.36511768526412, -0.436926650998958, 0.822060932993538]}
- {name: A15, position: [-0.03, -0.02, 0.01], axis: [0.508743783468603, 0.278266045021374, 0.814707168846706]}
- {name: A16, position: [0.03, 0.02, 0.01], axis: [-0.590895966776603, -0.250448893990633, 0.766888067416629]}
- {name: A17, position: [0.03, -0.02, 0.01], axis: [0.159438608122489, 0.665010806084848, 0.729616308774923]}
- {name: A18, position: [0.03, 0.02, 0.01], axis: [0.237980287989962, 0.550471871264042, -0.800216284185269]}
- {name: A19, position: [-0.03, -0.02, 0.01], axis: [0.269242638807243, -0.70094721622417, -0.660440308821092]}
