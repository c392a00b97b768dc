# Four triaxial MEMS accelerometers (N = 12 sensing axes) on the sphere, each triad aligned with the
# body axes (as parts soldered on boards parallel to the body frame), model 6, minimising GDOP.
# Closed-form bound for triaxial units: sqrt(22.5 / N) = 1.369306 (docs/math.md, Bounds).
name: triaxial-12
description: "four body-aligned triaxial units on the sphere a = 35 mm, model 6, GDOP"
n: 12
size: 0.035          # a [m]
mount: sphere
units: triaxial
axes: aligned
model: "6"
objective: gdop
constraints: []
references: [layouts/tetra-triads-12.yaml]   # evaluated as a start point (stationarity)
solver: {name: ipopt, starts: 20, seed: 0}
