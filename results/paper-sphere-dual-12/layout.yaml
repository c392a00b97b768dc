name: paper-sphere-dual-12
description: best of 20 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem paper-sphere-dual-12
status: optimised
size: 0.035
units:
- [A1, A2]
- [A3, A4]
- [A5, A6]
- [A7, A8]
- [A9, A10]
- [A11, A12]
design_model: '9'
accelerometers:
- {name: A1, position: [0.035, 0.0, 0.0], axis: [0.0, 0.666844951063218, 0.745196491699669]}
- {name: A2, position: [0.035, 0.0, 0.0], axis: [0.0, -0.745196491699669, 0.666844951063218]}
- {name: A3, position: [-0.035, 0.0, 0.0], axis: [0.0, 0.953898251395123, -0.300130181730073]}
- {name: A4, position: [-0.035, 0.0, 0.0], axis: [0.0, -0.300130181730073, -0.953898251395123]}
- {name: A5, position: [0.0, 0.035, 0.0], axis: [0.810545519339893, 0.0, -0.585675644941826]}
- {name: A6, position: [0.0, 0.035, 0.0], axis: [-0.585675644941826, 0.0, -0.810545519339893]}
- {name: A7, position: [0.0, -0.035, 0.0], axis: [-0.0590677301212, 0.0, 0.998253977331585]}
- {name: A8, position: [0.0, -0.035, 0.0], axis: [-0.998253977331585, 0.0, -0.0590677301212]}
- {name: A9, position: [0.0, 0.0, 0.035], axis: [0.610790790269499, 0.791792024790577, 0.0]}
- {name: A10, position: [0.0, 0.0, 0.035], axis: [-0.791792024790577, 0.610790790269499, 0.0]}
- {name: A11, position: [0.0, 0.0, -0.035], axis: [-0.906242873669863, -0.422757441002034, 0.0]}
- {name: A12, position: [0.0, 0.0, -0.035], axis: [-0.422757441002034, 0.906242873669863, 0.0]}
