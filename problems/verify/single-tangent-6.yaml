# Six single-axis accelerometers on the sphere a = 35 mm, axes tangent, model 6, GDOP: the minimal
# gyro-free array (chen-cube-6 is a reconstruction from the paper's Table II that fits this mount).
# Closed-form bound sqrt(18/6) = 1.732051 (docs/math.md, Bounds).
name: single-tangent-6
description: "N = 6 single tangent axes on the sphere a = 35 mm, model 6, GDOP (verification problem)"
n: 6
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
constraints: []
references: [../layouts/chen-cube-6.yaml]
solver: {name: ipopt, starts: 10, seed: 0}
