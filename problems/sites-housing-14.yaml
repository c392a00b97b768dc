# A housing with fourteen drilled sites (the corners of a 60 x 40 x 30 mm box and the centres of its six faces);
# each site takes one single-axis part along a body axis (the default allowed axes). Choosing 10 of the 14 sites
# and an axis at each is C(14, 10) x 3^10 = 59108049 selections, past the exact-enumeration limit (2000000):
# the optimiser solves it by branch and bound with the convex relaxation as node bound and reports the proven
# lower bound over the site list and the gap (issue 12).
name: sites-housing-14
description: "10 single-axis parts on 14 candidate sites of a box housing, body axes, model 6, GDOP (branch and bound)"
n: 10
size: 0.03           # normalising length a [m]
mount: sites
units: single
axes: free
model: "6"
objective: gdop
sites:
  - {point: [0.03, 0.02, 0.015]}
  - {point: [0.03, 0.02, -0.015]}
  - {point: [0.03, -0.02, 0.015]}
  - {point: [0.03, -0.02, -0.015]}
  - {point: [-0.03, 0.02, 0.015]}
  - {point: [-0.03, 0.02, -0.015]}
  - {point: [-0.03, -0.02, 0.015]}
  - {point: [-0.03, -0.02, -0.015]}
  - {point: [0.03, 0.0, 0.0]}
  - {point: [-0.03, 0.0, 0.0]}
  - {point: [0.0, 0.02, 0.0]}
  - {point: [0.0, -0.02, 0.0]}
  - {point: [0.0, 0.0, 0.015]}
  - {point: [0.0, 0.0, -0.015]}
# Regenerate: layout-opt optimize problems/sites-housing-14.yaml (the solver section is not used: discrete)
solver: {name: ipopt, starts: 1, seed: 0}
