name: sites-housing-14
source: branch and bound over the candidate sites (convex relaxation as node bound)
status: optimised
size: 0.03
meta:
  sites: [0, 1, 2, 3, 4, 5, 6, 7, 10, 11]
design_model: '6'
accelerometers:
- {name: A1, position: [0.03, 0.02, 0.015], axis: [0.0, 1.0, 0.0]}
- {name: A2, position: [0.03, 0.02, -0.015], axis: [0.0, 0.0, 1.0]}
- {name: A3, position: [0.03, -0.02, 0.015], axis: [0.0, 0.0, 1.0]}
- {name: A4, position: [0.03, -0.02, -0.015], axis: [0.0, 1.0, 0.0]}
- {name: A5, position: [-0.03, 0.02, 0.015], axis: [0.0, 1.0, 0.0]}
- {name: A6, position: [-0.03, 0.02, -0.015], axis: [0.0, 0.0, 1.0]}
- {name: A7, position: [-0.03, -0.02, 0.015], axis: [0.0, 0.0, 1.0]}
- {name: A8, position: [-0.03, -0.02, -0.015], axis: [0.0, 1.0, 0.0]}
- {name: A9, position: [0.0, 0.02, 0.0], axis: [1.0, 0.0, 0.0]}
- {name: A10, position: [0.0, -0.02, 0.0], axis: [1.0, 0.0, 0.0]}
