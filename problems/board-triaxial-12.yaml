# Four body-aligned triaxial MEMS parts on a printed-circuit board |x| <= 40 mm, |y| <= 25 mm, z = 0,
# model 6 (the only model a planar array resolves fully: see the note in result.json - under model 9 and 12
# alpha_x, alpha_y alias with the w_y w_z, w_x w_z columns when every r_z = 0).
name: board-triaxial-12
description: "four aligned triads on an 80 x 50 mm board, model 6, GDOP"
n: 12
size: 0.04           # half-length a [m] (|x| <= a)
half_width: 0.025    # b [m] (|y| <= b)
mount: plane
units: triaxial
axes: aligned
model: "6"
objective: gdop
solver: {name: ipopt, starts: 4, seed: 0}
