# Nine single-axis accelerometers on the sphere a = 35 mm, axes tangent, model 6, GDOP (the zou-nine-*
# guesses of the paper's Table II row [15] fit this mount). Bound sqrt(18/9) = 1.414214.
name: single-tangent-9
description: "N = 9 single tangent axes on the sphere a = 35 mm, model 6, GDOP (verification problem)"
n: 9
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/zou-nine-a.yaml, ../layouts/zou-nine-b.yaml]
solver: {name: ipopt, starts: 10, seed: 0}
