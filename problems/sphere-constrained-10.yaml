# Ten tangent single axes on the sphere a = 35 mm with mounting constraints: parts at least 30 mm apart
# (footprint) and nothing within 40 degrees of -z (cable exit). The bound sqrt(18/10) is still reached.
name: sphere-constrained-10
description: "N = 10 tangent single axes, min_separation 30 mm, keep-out cone 40 deg around -z, model 6"
n: 10
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
min_separation: 0.03
keep_out:
  - {direction: [0, 0, -1], angle_deg: 40}
solver: {name: ipopt, starts: 4, seed: 0}
