# Pareto front: GDOP vs the worst effective GDOP after any one sensor failure (fault tolerance), six
# dual units with tangent axes on the sphere a = 35 mm (the paper's mount), model 6. Finding: no trade-off
# here, the GDOP optimum also has the least worst-case GDOP found (1.3229 for every single failure), so
# the front is one point. The optimiser sees
# a log-sum-exp surrogate of the worst case (beta = 20, >= the max); reported values are the exact max.
name: gdop-worst-failure-12
description: "GDOP vs worst single-failure GDOP, six dual units on the sphere a = 35 mm, model 6"
n: 12
size: 0.035
mount: sphere
units: dual
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/paper-spherical-12.yaml, ../layouts/tetra-triads-12.yaml]
solver: {name: ipopt, starts: 2, seed: 0}
pareto: {objectives: [gdop, worst_failure_gdop], points: 9, starts: 1, seed: 0}
