# The design card's exploration of N = 9..18 arrays: `layout-opt sweep problems/sweeps/design-card.yaml`
# (results in results/sweep/design-card/, write-up in results/sweep/README.md). Every problem minimises
# GDOP; the base is the seed paper's problem (sphere a = 35 mm), each family overrides mount/units/axes/model.
name: design-card
description: "N = 9..18: sphere (free, tangent, dual, triaxial), cube (half-side 35 mm) and the model-9-valid family"
base: ../paper-sphere-dual-12.yaml
solver: {name: ipopt, starts: 4, seed: 0}
families:
  - label: sphere-free            # single axes, any direction, model 6
    set: {units: single, axes: free, model: "6"}
    n: [9, 10, 11, 12, 13, 14, 15, 16, 17, 18]
  - label: sphere-tangent         # single axes tangent to the sphere, model 6
    set: {units: single, axes: tangent, model: "6"}
    n: [9, 10, 11, 12, 13, 14, 15, 16, 17, 18]
  - label: sphere-dual            # dual-axis units (tangent pairs), model 6; even N only
    set: {units: dual, axes: tangent, model: "6"}
    n: [10, 12, 14, 16, 18]
  - label: triaxial               # body-aligned triads on the sphere, model 6; N multiple of 3
    set: {units: triaxial, axes: aligned, model: "6"}
    n: [9, 12, 15, 18]
  - label: cube                   # single free axes on the cube of half-side a (faces, edges, corners)
    set: {mount: cube, units: single, axes: free, model: "6", max_pieces: 3}
    n: [9, 10, 11, 12, 13, 14, 15, 16, 17, 18]
  - label: model9-valid           # single axes where model 9 is exact (face and ring types), model 9
    set: {units: single, axes: tangent, model: "9", max_pieces: 6}
    n: [9, 10, 11, 12, 13, 14, 15, 16, 17, 18]
