# Pareto front: GDOP vs the worst effective GDOP after any one sensor failure (fault tolerance), N = 7
# single accelerometers with tangent axes on the sphere a = 35 mm, model 6: one sensor of redundancy and
# no layout reaching sqrt(18/7). Here the two objectives conflict; on the paper's mount (six dual units,
# gdop-worst-failure-12.yaml) and for N = 8 single axes they do not. The optimiser sees a log-sum-exp
# surrogate of the worst case (beta = 20, >= the max); reported values are the exact max.
name: gdop-worst-failure-7
description: "GDOP vs worst single-failure GDOP, N = 7 single tangent axes on the sphere a = 35 mm, model 6"
n: 7
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
constraints: []
references: []
solver: {name: ipopt, starts: 2, seed: 0}
pareto: {objectives: [gdop, worst_failure_gdop], points: 9, starts: 2, seed: 0}
