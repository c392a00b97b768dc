# wang-edges-12 (a GUESS reproducing the paper's Table II row [20]) has its sensors at the cube-edge
# midpoints, |r| = a / sqrt(2) = 24.7487 mm, not on the a = 35 mm sphere. This problem is the sphere
# of that radius (so w'GDOP is normalised by 24.7487 mm here, not 35 mm), single tangent axes, model 6.
name: single-tangent-12-r0707
description: "N = 12 single tangent axes on the sphere a = 24.7487 mm (= 35 mm / sqrt 2), model 6, GDOP"
n: 12
size: 0.024748737341529166
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/wang-edges-12.yaml]
solver: {name: ipopt, starts: 10, seed: 0}
