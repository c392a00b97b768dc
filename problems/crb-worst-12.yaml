# Estimation-aware design (issue 17) through the ordinary front door: `layout-opt optimize problems/crb-worst-12.yaml`.
# N = 12 single free axes on the sphere a = 35 mm, minimising crb_worst = the worst case over the directions d of
# omega = omega0 d (omega0 = 1 rad/s) of tr CRB_f + tr CRB_alpha + tr CRB_omega [SI units, unit weights] when f,
# alpha and omega are all estimated from one sample with sigma = 0.01 m/s^2 (layout_opt.crb, docs/crb.md).
# The solver sees a smoothed maximum over 64 directions; because crb_worst is a worst-case-over-directions term
# (layout_opt.terms: worst_over_directions) the command refines the best of the 8 starts with the exchange loop
# (layout_opt.optimize.worst_case) until the smoothed and the true worst case agree to exchange_tol, and reports
# the true worst case, re-checked over 2000 + 13 directions (result.json: worst_case). Result: results/crb-worst-12/.
name: crb-worst-12
description: N = 12 single free axes on the sphere (a = 35 mm) minimising the true worst-case Cramer-Rao bound over the directions of omega at omega0 = 1 rad/s, sigma = 0.01 m/s^2 (exchange loop)
n: 12
size: 0.035
mount: sphere
units: single
axes: free
model: "6"
objective: crb_worst
crb:
  omega: 1.0              # omega0 [rad/s]
  sigma: 0.01             # reading noise [m/s^2]
  weights: {f: 1, alpha: 1, omega: 1}
  directions: 64          # Fibonacci hemisphere of the smoothed worst case (the solver's set)
  check_directions: 4096  # grid of the true worst case that is reported (+ 13 structured, + refinement)
  exchange_tol: 1.0e-4    # stop when (true - smoothed) / true <= 1e-4
  exchange_rounds: 16
solver:
  name: ipopt
  starts: 8
  seed: 0
  options: {hessian: limited-memory}   # the exact Hessian of 64 inlined directions is expensive to build
