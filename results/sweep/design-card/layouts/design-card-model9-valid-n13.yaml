name: design-card-model9-valid-n13
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem design-card-model9-valid-n13
status: optimised
size: 0.035
accelerometers:
- {name: A1, position: [0.035, 0.0, 0.0], axis: [0.0, -0.718558661259086, 0.695466354563289]}
- {name: A2, position: [0.035, 0.0, 0.0], axis: [0.0, 0.718558661241141, 0.69546635458183]}
- {name: A3, position: [-0.035, 0.0, 0.0], axis: [0.0, 0.495547762055886, -0.868580690276616]}
- {name: A4, position: [-0.035, 0.0, 0.0], axis: [0.0, -0.495547762055895, -0.868580690276611]}
- {name: A5, position: [0.0, 0.035, 0.0], axis: [1.0, 0.0, 6.88323196470627e-14]}
- {name: A6, position: [0.0, -0.035, 0.0], axis: [-1.0, 0.0, 6.87100813090329e-14]}
- {name: A7, position: [0.0, 0.0, 0.035], axis: [-1.0, -6.20390143397886e-14, 0.0]}
- {name: A8, position: [0.0, 0.0, -0.035], axis: [7.0667918002729e-14, -1.0, 0.0]}
- {name: A9, position: [0.0, -9.09280800756207e-17, -0.035], axis: [1.0, 0.0, 0.0]}
- {name: A10, position: [0.00883218628353813, 0.0, 0.033867277502818], axis: [0.0, 1.0, 0.0]}
- {name: A11, position: [-0.0339553288225173, 0.0, 0.0084873814898782], axis: [0.0, 1.0, 0.0]}
- {name: A12, position: [0.00637041415938116, -0.0344153719061404, 0.0], axis: [0.0, 0.0, 1.0]}
- {name: A13, position: [0.00637041415938053, 0.0344153719061405, 0.0], axis: [0.0, 0.0, 1.0]}
