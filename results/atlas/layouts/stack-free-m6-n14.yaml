name: atlas-stack-free-m6-n14
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n14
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
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
accelerometers:
- {name: A1, position: [-0.03, -0.02, -0.01], axis: [0.0687913581814861, -0.658757577585379, 0.749203712626539]}
- {name: A2, position: [-0.03, 0.02, -0.01], axis: [-0.143100577936713, 0.497126960204526, 0.855796126441331]}
- {name: A3, position: [0.03, -0.02, -0.01], axis: [-0.294304725097698, 0.410203556322335, -0.863202045390115]}
- {name: A4, position: [0.03, -0.02, -0.01], axis: [0.826321877268143, 0.561371714861651, -0.045320557160536]}
- {name: A5, position: [-0.03, 0.02, -0.01], axis: [0.589541237370622, 0.760147923628957, 0.273159776764627]}
- {name: A6, position: [0.03, -0.02, -0.01], axis: [-0.870936045004891, -0.477214987522831, -0.117201796892469]}
- {name: A7, position: [0.03, 0.02, -0.01], axis: [-0.422976710706234, 0.700515545490405, 0.574777063500637]}
- {name: A8, position: [0.03, 0.02, -0.01], axis: [0.896672091855439, -0.320577275943596, 0.305302096023225]}
- {name: A9, position: [-0.03, -0.02, 0.01], axis: [0.468309387186234, -0.778336601747084, -0.418184710689014]}
- {name: A10, position: [0.03, -0.02, 0.01], axis: [0.340813564799659, -0.491412828299279, -0.801473359651743]}
- {name: A11, position: [-0.03, -0.02, 0.01], axis: [-0.445033005942654, -0.265653678567755, -0.85520392111184]}
- {name: A12, position: [0.03, 0.02, 0.01], axis: [0.676408041789498, 0.150071200153911, -0.721076137371679]}
- {name: A13, position: [-0.03, 0.02, 0.01], axis: [0.0312982853041303, -0.632358577974519, 0.77404331028636]}
- {name: A14, position: [0.03, 0.02, 0.01], axis: [0.232214331369909, -0.730139092983207, 0.642630071817439]}
