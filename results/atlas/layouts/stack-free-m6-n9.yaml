name: atlas-stack-free-m6-n9
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n9
status: optimised
size: 0.03
meta:
  board:
    units:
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
- {name: A1, position: [-0.03, 0.02, -0.01], axis: [-0.0878227116252973, 0.610050243511244, 0.78748071196357]}
- {name: A2, position: [0.03, -0.02, -0.01], axis: [0.340848722881365, 0.678654694130054, -0.650576632108306]}
- {name: A3, position: [0.03, 0.02, -0.01], axis: [0.71908720573081, 0.141993154931899, 0.68025843214674]}
- {name: A4, position: [-0.03, -0.02, -0.01], axis: [-0.308073949471311, 0.642788585254148, -0.701365294496469]}
- {name: A5, position: [0.03, -0.02, 0.01], axis: [-0.567502832270526, -0.66024176466076, -0.491956652117417]}
- {name: A6, position: [-0.03, -0.02, 0.01], axis: [-0.317520064136195, 0.652902509213074, 0.687676757157182]}
- {name: A7, position: [0.03, 0.02, 0.01], axis: [-0.847529401135395, 0.52892558224369, -0.0439504568719475]}
- {name: A8, position: [0.03, 0.02, 0.01], axis: [0.718925328134383, 0.05918088667035, -0.692563351051571]}
- {name: A9, position: [-0.03, 0.02, 0.01], axis: [-0.11721507227719, -0.681164959050323, 0.722685910609184]}
