# Pareto front for model 12 (f, alpha and the six angular-rate products all estimated): the effective
# (f, alpha) GDOP vs the rate-product GDOP sqrt(tr [(H^T H)^-1]_qq) (rate unknowns scaled by a), N = 12
# single accelerometers with FREE axes on the sphere a = 35 mm (tangent axes make the squared-rate
# columns sum to zero: no layout with u.r = 0 identifies model 12). Sensing across the lever arm feeds
# alpha, along it the squared rates: the trade-off this front shows. The references are extra starts
# (reference_starts); the GDOP end is an infimum approached as Q loses rank (IPOPT stops at max_iter there).
name: model12-rate-gdop-12
description: "model 12: (f, alpha) GDOP vs rate-product GDOP, N = 12 single free axes on the sphere a = 35 mm"
n: 12
size: 0.035
mount: sphere
units: single
axes: free
model: "12"
objective: gdop
constraints: []
references: [../layouts/paper-spherical-12.yaml, ../layouts/tetra-triads-12.yaml]
solver: {name: ipopt, starts: 1, seed: 0, options: {max_iter: 150}}
pareto: {objectives: [gdop, rate_gdop], points: 9, starts: 0, seed: 0, spacing: log, reference_starts: true, refine: 2}
