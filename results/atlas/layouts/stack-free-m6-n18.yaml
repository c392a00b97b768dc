name: atlas-stack-free-m6-n18
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n18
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
accelerometers:
- {name: A1, position: [-0.03, 0.02, -0.01], axis: [0.165976748626273, -0.501143692761944, -0.849297779415661]}
- {name: A2, position: [0.03, -0.02, -0.01], axis: [0.866883695551142, 0.309815591471413, 0.390546998028167]}
- {name: A3, position: [-0.03, -0.02, -0.01], axis: [0.189556376606257, -0.74439195413626, 0.640272597184283]}
- {name: A4, position: [-0.03, 0.02, -0.01], axis: [-0.606954630513855, -0.694358506445399, -0.386616529683748]}
- {name: A5, position: [-0.03, -0.02, -0.01], axis: [0.240288272232508, 0.542858739024737, -0.804714816374092]}
- {name: A6, position: [0.03, -0.02, -0.01], axis: [0.479681759405863, -0.417708076684901, 0.771638109715621]}
- {name: A7, position: [0.03, 0.02, -0.01], axis: [0.393907406386603, -0.694884954788748, -0.601640968354067]}
- {name: A8, position: [0.03, 0.02, -0.01], axis: [-0.393907406398044, 0.694884954790032, 0.601640968345094]}
- {name: A9, position: [0.03, -0.02, -0.01], axis: [0.85294417623392, 0.201810040850749, 0.481413480950065]}
- {name: A10, position: [0.03, -0.02, 0.01], axis: [-0.861772369147139, -0.254072308733535, 0.439085009661384]}
- {name: A11, position: [-0.03, 0.02, 0.01], axis: [0.606954630470746, 0.694358506451265, -0.386616529740891]}
- {name: A12, position: [0.03, -0.02, 0.01], axis: [-0.862209330677255, -0.257431700877743, 0.436261377474871]}
- {name: A13, position: [0.03, 0.02, 0.01], axis: [0.393907406448283, -0.694884954813726, 0.601640968284835]}
- {name: A14, position: [0.03, 0.02, 0.01], axis: [-0.393907406454944, 0.694884954814157, -0.601640968279976]}
- {name: A15, position: [0.03, -0.02, 0.01], axis: [-0.47227021263569, 0.424698966233214, 0.772393445296812]}
- {name: A16, position: [-0.03, 0.02, 0.01], axis: [0.165976748631936, -0.501143692755818, 0.84929777941817]}
- {name: A17, position: [-0.03, -0.02, 0.01], axis: [0.18955637653379, -0.744391954119875, -0.640272597224787]}
- {name: A18, position: [-0.03, -0.02, 0.01], axis: [0.240288272181458, 0.542858739057312, 0.80471481636736]}
