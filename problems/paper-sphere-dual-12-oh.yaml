# The seed paper's problem with the layout constrained to be O_h-symmetric (union of orbits of seed units
# under the cube's 48 symmetries). Exactly two orbit combinations hold 12 sensors: six dual units at the
# face centres with the axes along the body axes, or turned by 45 degrees; both reach sqrt(1.5), and the
# optimiser's best (angle 0) is equivalent to the paper's layout:
#   layout-opt compare results/paper-sphere-dual-12-oh/layout.yaml problems/layouts/paper-spherical-12.yaml
name: paper-sphere-dual-12-oh
description: "seed paper's problem (N = 12 dual, tangent, model 9, GDOP) with symmetry Oh"
n: 12
size: 0.035          # a [m]
mount: sphere
units: dual
axes: tangent
model: "9"
objective: gdop
symmetry: Oh
solver: {name: ipopt, starts: 5, seed: 0}
