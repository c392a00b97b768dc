# Guide example (docs/guides/design-sphere.md): twelve single-axis accelerometers on a sphere of
# radius 30 mm, every axis tangent to the sphere, decoded with model 11 (exact whenever every axis is
# perpendicular to its lever arm, so it needs no angular-rate input), minimising GDOP.
# Closed-form bound sqrt(18/N) = 1.224745 (docs/math.md, Bounds).
name: sphere-tangent-12
description: "N = 12 single tangent axes on the sphere a = 30 mm, model 11, GDOP (user guide example)"
n: 12
size: 0.030          # a [m]: the sphere radius
mount: sphere
units: single
axes: tangent
model: "11"
objective: gdop
constraints: []
solver: {name: "nlopt:LD_LBFGS", starts: 4, seed: 0}
