# Twelve single-axis accelerometers on the sphere a = 35 mm, axes tangent, model 6, GDOP: the paper's
# mount with the dual-unit pairing dropped (every dual-unit layout is also a point here).
# Bound sqrt(18/12) = 1.224745.
name: single-tangent-12
description: "N = 12 single tangent axes on the sphere a = 35 mm, model 6, GDOP (verification problem)"
n: 12
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/paper-spherical-12.yaml]
solver: {name: ipopt, starts: 10, seed: 0}
