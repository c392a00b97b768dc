# Twelve single-axis accelerometers on a cube of half-side a = 20 mm (faces, edges and corners allowed),
# free axes, model 6. The closed-form bound uses the corner radius sqrt(3) a: GDOP >= sqrt(12/N) = 1.
# The face of each unit is enumerated as face-count patterns up to the cube's symmetries (max_pieces of them).
name: cube-single-12
description: "N = 12 single axes on the cube of half-side 20 mm, free axes, model 6, GDOP"
n: 12
size: 0.02           # half-side a [m]
mount: cube
units: single
axes: free
model: "6"
objective: gdop
max_pieces: 4
solver: {name: ipopt, starts: 4, seed: 0}
