name: board-triaxial-32
description: best of 4 starts of layout-opt optimize (ipopt, seed 0)
source: layout-opt optimize, problem board-triaxial-32
status: optimised
size: 0.04
units:
- [A1, A2, A3]
- [A4, A5, A6]
- [A7, A8, A9]
- [A10, A11, A12]
- [A13, A14, A15]
- [A16, A17, A18]
- [A19, A20, A21]
- [A22, A23, A24]
- [A25, A26, A27]
- [A28, A29, A30]
- [A31, A32, A33]
- [A34, A35, A36]
- [A37, A38, A39]
- [A40, A41, A42]
- [A43, A44, A45]
- [A46, A47, A48]
- [A49, A50, A51]
- [A52, A53, A54]
- [A55, A56, A57]
- [A58, A59, A60]
- [A61, A62, A63]
- [A64, A65, A66]
- [A67, A68, A69]
- [A70, A71, A72]
- [A73, A74, A75]
- [A76, A77, A78]
- [A79, A80, A81]
- [A82, A83, A84]
- [A85, A86, A87]
- [A88, A89, A90]
- [A91, A92, A93]
- [A94, A95, A96]
meta:
  board:
    units:
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
    - level: top
      part: 0
      orientation_deg: 0.0
design_model: '6'
accelerometers:
- {name: A1, position: [-0.0385, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A2, position: [-0.0385, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A3, position: [-0.0385, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A4, position: [0.0165000060820063, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A5, position: [0.0165000060820063, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A6, position: [0.0165000060820063, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A7, position: [0.0285000002001491, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A8, position: [0.0285000002001491, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A9, position: [0.0285000002001491, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A10, position: [0.0366955825634933, 0.0153044179672289, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A11, position: [0.0366955825634933, 0.0153044179672289, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A12, position: [0.0366955825634933, 0.0153044179672289, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A13, position: [0.0300000003666803, 0.0197919032985726, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A14, position: [0.0300000003666803, 0.0197919032985726, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A15, position: [0.0300000003666803, 0.0197919032985726, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A16, position: [0.0225000082942135, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A17, position: [0.0225000082942135, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A18, position: [0.0225000082942135, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A19, position: [0.0125000079371647, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A20, position: [0.0125000079371647, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A21, position: [0.0125000079371647, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A22, position: [-0.0385, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A23, position: [-0.0385, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A24, position: [-0.0385, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A25, position: [0.0385, -0.0195000023613453, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A26, position: [0.0385, -0.0195000023613453, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A27, position: [0.0385, -0.0195000023613453, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A28, position: [-0.0385, 0.0155000043375828, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A29, position: [-0.0385, 0.0155000043375828, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A30, position: [-0.0385, 0.0155000043375828, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A31, position: [-0.0305000043512562, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A32, position: [-0.0305000043512562, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A33, position: [-0.0305000043512562, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A34, position: [0.0385, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A35, position: [0.0385, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A36, position: [0.0385, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A37, position: [0.0305000043598021, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A38, position: [0.0305000043598021, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A39, position: [0.0305000043598021, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A40, position: [0.0245000021811419, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A41, position: [0.0245000021811419, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A42, position: [0.0245000021811419, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A43, position: [-0.0240000051076569, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A44, position: [-0.0240000051076569, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A45, position: [-0.0240000051076569, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A46, position: [0.026500006334867, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A47, position: [0.026500006334867, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A48, position: [0.026500006334867, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A49, position: [-0.0345000023731499, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A50, position: [-0.0345000023731499, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A51, position: [-0.0345000023731499, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A52, position: [0.0225635140821424, 0.0200000006450089, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A53, position: [0.0225635140821424, 0.0200000006450089, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A54, position: [0.0225635140821424, 0.0200000006450089, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A55, position: [-0.0225000082397433, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A56, position: [-0.0225000082397433, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A57, position: [-0.0225000082397433, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A58, position: [0.01850001020549, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A59, position: [0.01850001020549, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A60, position: [0.01850001020549, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A61, position: [-0.0385, -0.0130000031267302, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A62, position: [-0.0385, -0.0130000031267302, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A63, position: [-0.0385, -0.0130000031267302, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A64, position: [-0.0320000011764803, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A65, position: [-0.0320000011764803, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A66, position: [-0.0320000011764803, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A67, position: [-0.0200000070138901, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A68, position: [-0.0200000070138901, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A69, position: [-0.0200000070138901, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A70, position: [-0.0385, 0.0195000023741039, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A71, position: [-0.0385, 0.0195000023741039, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A72, position: [-0.0385, 0.0195000023741039, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A73, position: [0.0385, 0.0117345355169637, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A74, position: [0.0385, 0.0117345355169637, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A75, position: [0.0385, 0.0117345355169637, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A76, position: [-0.0310000002614122, -0.0196270193221645, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A77, position: [-0.0310000002614122, -0.0196270193221645, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A78, position: [-0.0310000002614122, -0.0196270193221645, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A79, position: [-0.0385, -0.0170000011679, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A80, position: [-0.0385, -0.0170000011679, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A81, position: [-0.0385, -0.0170000011679, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A82, position: [0.0345000023771001, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A83, position: [0.0345000023771001, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A84, position: [0.0345000023771001, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A85, position: [0.0205000041449597, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A86, position: [0.0205000041449597, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A87, position: [0.0205000041449597, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A88, position: [-0.026500006315931, 0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A89, position: [-0.026500006315931, 0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A90, position: [-0.026500006315931, 0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A91, position: [0.0345006128265824, 0.0118044183166212, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A92, position: [0.0345006128265824, 0.0118044183166212, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A93, position: [0.0345006128265824, 0.0118044183166212, 0.0008], axis: [0.0, 0.0, 1.0]}
- {name: A94, position: [-0.0280000031503874, -0.0235, 0.0008], axis: [1.0, 0.0, 0.0]}
- {name: A95, position: [-0.0280000031503874, -0.0235, 0.0008], axis: [0.0, 1.0, 0.0]}
- {name: A96, position: [-0.0280000031503874, -0.0235, 0.0008], axis: [0.0, 0.0, 1.0]}
