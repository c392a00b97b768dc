# A housing with ten drilled sites (the corners of a 60 x 40 x 30 mm box and the centres of its two large
# faces); each site takes one single-axis part along a body axis (the default allowed axes). The optimiser
# picks 8 sites and their axes by exact enumeration (45 site subsets x 3^8 axis choices).
name: sites-housing-8
description: "8 single-axis parts on 10 candidate sites of a box housing, body axes, model 6, GDOP"
n: 8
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
  - {point: [0.0, 0.0, 0.015]}
  - {point: [0.0, 0.0, -0.015]}
solver: {name: ipopt, starts: 1, seed: 0}
