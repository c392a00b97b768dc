# Estimation-aware design (issue 17): N = 12 single free axes on the sphere a = 35 mm, minimising the worst case over
# the directions of omega (|omega| = omega0) of tr CRB_f + tr CRB_alpha + tr CRB_omega (SI units, unit weights)
# when f, alpha and omega are all estimated from one sample (layout_opt.crb). The value reported for a layout is its
# true worst case over all directions; `layout-opt optimize` (like `layout-opt crb-study`) adds the exchange loop
# (layout_opt.optimize.worst_case) that makes the solver's smoothed worst case agree with it (results/crb/README.md).
# problems/crb-worst-12.yaml is the same problem with a tighter loop tolerance; its result is results/crb-worst-12/.
name: crb-sphere-single-12
description: N = 12 single free axes on the sphere (a = 35 mm) minimising the worst-case Cramer-Rao bound over the directions of omega at omega0 = 1 rad/s
n: 12
size: 0.035
mount: sphere
units: single
axes: free
model: "6"
objective: crb_worst
crb:
  omega: 1.0            # omega0 [rad/s]
  sigma: 0.01           # reading noise [m/s^2]
  weights: {f: 1, alpha: 1, omega: 1}
  directions: 64        # Fibonacci hemisphere of the smoothed worst case
solver:
  name: ipopt
  starts: 8
  seed: 0
  options: {hessian: limited-memory}   # the exact Hessian of 64 inlined directions is expensive to build
