# Guide example (docs/guides/fault-tolerance.md): ten single free axes on the sphere a = 35 mm, model 6,
# minimising GDOP subject to "every single fault isolable": the parity vectors of any two sensors at
# least 45 degrees apart (layout_opt.redundancy.isolability_function).
name: isolable-10
description: "N = 10 single free axes on the sphere a = 35 mm, model 6, GDOP, single faults isolable at 45 deg"
n: 10
size: 0.035
mount: sphere
units: single
axes: free
model: "6"
objective: gdop
constraints:
  - isolable: {min_angle_deg: 45}
solver: {name: "nlopt:LD_SLSQP", starts: 4, seed: 0}
