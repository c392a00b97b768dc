# wang-tetra-triads-12 (a GUESS for the paper's Table II row [20]) has its triads at the cube corners
# (+-1, +-1, +-1) a / 2, |r| = (sqrt 3 / 2) a = 30.3109 mm. This problem is the sphere of that radius
# (w'GDOP normalised by 30.3109 mm here), body-aligned triads, model 6. Bound sqrt(22.5/12) = 1.369306.
name: triaxial-12-r0866
description: "four body-aligned triads on the sphere a = 30.3109 mm (= 35 mm sqrt(3)/2), model 6, GDOP"
n: 12
size: 0.030310889132455353
mount: sphere
units: triaxial
axes: aligned
model: "6"
objective: gdop
constraints: []
references: [../layouts/wang-tetra-triads-12.yaml]
solver: {name: ipopt, starts: 10, seed: 0}
