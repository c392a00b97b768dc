name: atlas-stack-free-m6-n20
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n20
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
- {name: A1, position: [0.03, 0.02, -0.01], axis: [-0.0904607741577469, 0.670508088277525, 0.736366587979927]}
- {name: A2, position: [0.03, -0.02, -0.01], axis: [0.0904607743068635, 0.67050808841007, -0.736366587840918]}
- {name: A3, position: [-0.03, 0.02, -0.01], axis: [0.710101691618757, 0.668166012262919, 0.222058027589294]}
- {name: A4, position: [-0.03, 0.02, -0.01], axis: [-0.868067367226796, -0.22895354584574, 0.440498944153787]}
- {name: A5, position: [-0.03, -0.02, -0.01], axis: [0.861224128178381, -0.203452299061971, -0.465725415937101]}
- {name: A6, position: [-0.03, 0.02, -0.01], axis: [0.361033430912949, -0.434720185362739, -0.825029225058974]}
- {name: A7, position: [-0.03, -0.02, -0.01], axis: [-0.291218088819751, -0.48300079270334, 0.825773733532447]}
- {name: A8, position: [-0.03, -0.02, -0.01], axis: [-0.749410123663012, 0.642778795135823, -0.158807704709594]}
- {name: A9, position: [0.03, 0.02, -0.01], axis: [-0.0904607741540873, 0.670508088275978, 0.736366587981786]}
- {name: A10, position: [0.03, -0.02, -0.01], axis: [-0.0904607742901581, -0.670508088402304, 0.736366587850042]}
- {name: A11, position: [-0.03, 0.02, 0.01], axis: [0.625073118800771, 0.704418008662525, -0.336272010765988]}
- {name: A12, position: [0.03, -0.02, 0.01], axis: [0.090460773477263, 0.670508088001493, 0.736366588314868]}
- {name: A13, position: [-0.03, 0.02, 0.01], axis: [-0.877256707360389, -0.272847673792634, -0.394936471216773]}
- {name: A14, position: [0.03, 0.02, 0.01], axis: [0.0904607746933498, -0.670508088436589, 0.736366587769292]}
- {name: A15, position: [0.03, -0.02, 0.01], axis: [-0.0904607734755761, -0.670508088000735, -0.736366588315765]}
- {name: A16, position: [-0.03, -0.02, 0.01], axis: [-0.0816632407668501, 0.667132062617818, 0.740449813380186]}
- {name: A17, position: [-0.03, -0.02, 0.01], axis: [-0.863231678133969, 0.490360879183749, -0.119905287757265]}
- {name: A18, position: [-0.03, -0.02, 0.01], axis: [0.797679566833208, -0.048251435921671, 0.601148157768351]}
- {name: A19, position: [0.03, 0.02, 0.01], axis: [-0.0904607746926807, 0.670508088436283, -0.736366587769653]}
- {name: A20, position: [-0.03, 0.02, 0.01], axis: [-0.477320405588322, 0.342339892271441, -0.8093013212448]}
