# Pareto front: GDOP vs the number of accelerometers N (cost), single tangent axes on the sphere
# a = 35 mm, model 6. Each N is optimised (multi-start); the closed-form bound sqrt(18/N) is drawn.
# A point is dominated when a smaller N reaches the same or a lower GDOP.
name: gdop-n
description: "GDOP vs N (cost), single tangent axes on the sphere a = 35 mm, model 6"
n: 12
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/paper-spherical-12.yaml, ../layouts/chen-cube-6.yaml, ../layouts/zou-nine-a.yaml]
solver: {name: ipopt, starts: 3, seed: 0}
pareto: {objectives: [gdop, n], values: [6, 7, 8, 9, 10, 11, 12, 14, 16], starts: 4, seed: 0}
