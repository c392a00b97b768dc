name: atlas-stack-free-m6-n15
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n15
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
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
accelerometers:
- {name: A1, position: [0.03, -0.02, -0.01], axis: [-0.62473530664913, -0.717483882017095, 0.308095237989322]}
- {name: A2, position: [0.03, -0.02, -0.01], axis: [0.442704867770438, -0.373082024973681, 0.815366299704554]}
- {name: A3, position: [-0.03, 0.02, -0.01], axis: [0.0298599837901147, -0.591030842974341, -0.806096100983682]}
- {name: A4, position: [-0.03, -0.02, -0.01], axis: [-0.41900741180251, -0.461021901768106, 0.782234999820821]}
- {name: A5, position: [0.03, 0.02, -0.01], axis: [0.049005002933367, -0.626249157946555, -0.778081295147706]}
- {name: A6, position: [-0.03, -0.02, -0.01], axis: [-0.477143789404875, 0.794435228188322, -0.375774496800574]}
- {name: A7, position: [0.03, 0.02, -0.01], axis: [-0.867856563135629, 0.20623999266802, -0.451984569699796]}
- {name: A8, position: [0.03, -0.02, 0.01], axis: [-0.33351824875398, 0.459132851370321, 0.823384844735824]}
- {name: A9, position: [-0.03, 0.02, 0.01], axis: [0.228874686606278, -0.36011935533804, 0.904395061763272]}
- {name: A10, position: [0.03, -0.02, 0.01], axis: [0.715610346411143, 0.680272990697696, 0.158525992305791]}
- {name: A11, position: [0.03, 0.02, 0.01], axis: [0.795814181260755, -0.0763704501095258, -0.600705704363079]}
- {name: A12, position: [0.03, 0.02, 0.01], axis: [0.439071597367269, -0.707277230294987, 0.554053293367711]}
- {name: A13, position: [-0.03, -0.02, 0.01], axis: [0.396938151294638, 0.446122264392842, 0.80213155358694]}
- {name: A14, position: [-0.03, -0.02, 0.01], axis: [-0.557056068103921, 0.740199142151712, 0.376555131350602]}
- {name: A15, position: [-0.03, 0.02, 0.01], axis: [0.671331048695501, 0.667540225463401, -0.322032095365773]}
