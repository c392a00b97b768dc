# Six body-aligned triaxial units (N = 18) on the sphere a = 35 mm, model 6, GDOP.
# Triaxial bound sqrt(22.5 / 18) = 1.118034.
name: triaxial-18
description: "six body-aligned triaxial units on the sphere a = 35 mm, model 6, GDOP (verification problem)"
n: 18
size: 0.035
mount: sphere
units: triaxial
axes: aligned
model: "6"
objective: gdop
constraints: []
references: [../layouts/octa-triads-18.yaml]
solver: {name: ipopt, starts: 10, seed: 0}
