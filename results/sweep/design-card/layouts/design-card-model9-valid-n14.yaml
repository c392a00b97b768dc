name: design-card-model9-valid-n14
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem design-card-model9-valid-n14
status: optimised
size: 0.035
accelerometers:
- {name: A1, position: [0.035, 0.0, 0.0], axis: [0.0, 4.46688671428666e-18, -1.0]}
- {name: A2, position: [-0.035, 0.0, 0.0], axis: [0.0, 1.0, -2.89487917749038e-18]}
- {name: A3, position: [0.0, 0.035, 0.0], axis: [-1.0, 0.0, -6.19405536392585e-18]}
- {name: A4, position: [0.0, -0.035, 0.0], axis: [-1.0, 0.0, 3.42121667751531e-19]}
- {name: A5, position: [0.0, -0.0212878136309763, 0.0277818104307984], axis: [1.0, 0.0, 0.0]}
- {name: A6, position: [0.0, 1.80022179981979e-16, -0.035], axis: [1.0, 0.0, 0.0]}
- {name: A7, position: [0.0, 0.0212878136309742, 0.0277818104308], axis: [1.0, 0.0, 0.0]}
- {name: A8, position: [4.71594483383519e-19, 0.0, 0.035], axis: [0.0, 1.0, 0.0]}
- {name: A9, position: [5.02718955559735e-19, 0.0, -0.035], axis: [0.0, 1.0, 0.0]}
- {name: A10, position: [0.035, 0.0, 1.77763669332967e-20], axis: [0.0, 1.0, 0.0]}
- {name: A11, position: [0.0108155948031232, -0.0332869780703304, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A12, position: [-0.0283155948031232, 0.0205724838302365, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A13, position: [-0.0283155948031232, -0.0205724838302366, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A14, position: [0.0108155948031232, 0.0332869780703304, 0.0], axis: [0.0, 0.0, 1.0]}
