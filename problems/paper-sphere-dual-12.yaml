# The seed paper's design problem: six dual-axis accelerometers (N = 12 sensing axes) on a sphere,
# both axes of each unit tangent, decoded with the paper's 9-unknown model, minimising GDOP.
name: paper-sphere-dual-12
description: "seed paper's problem: N = 12 as six dual units on the sphere a = 35 mm, tangent axes, model 9, GDOP"
n: 12
size: 0.035          # a [m]
mount: sphere
units: dual
axes: tangent
model: "9"
objective: gdop
constraints: []
references: [layouts/paper-spherical-12.yaml]   # evaluated as start points (stationarity)
solver: {name: ipopt, starts: 20, seed: 0}
