# The seed paper's mount and units (six dual-axis units, N = 12, tangent axes on the sphere) under the
# smooth 6-unknown model (the angular-rate terms supplied from elsewhere), minimising GDOP. Every
# layout with A = D = 4 I and B = 0 is optimal here (a continuum); the benchmark uses this problem.
name: paper-sphere-dual-12-model6
description: "the paper's mount and units under model 6 (rate terms known), GDOP"
n: 12
size: 0.035          # a [m]
mount: sphere
units: dual
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [layouts/paper-spherical-12.yaml]   # evaluated as start points (stationarity)
solver: {name: ipopt, starts: 20, seed: 0}
