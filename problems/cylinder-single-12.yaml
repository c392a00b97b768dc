# Twelve single axes tangent to the lateral surface of a cylinder (radius 30 mm, height 60 mm), model 6.
name: cylinder-single-12
description: "N = 12 tangent single axes on a cylinder R = 30 mm, h = 60 mm, model 6, GDOP"
n: 12
size: 0.03           # radius R [m]
height: 0.06         # h [m]
mount: cylinder
units: single
axes: tangent
model: "6"
objective: gdop
solver: {name: ipopt, starts: 4, seed: 0}
