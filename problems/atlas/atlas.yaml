# The atlas: for every family (mount, units, axes, decoding model) and every N = 6..24 that can be posed, the
# best layout found and a proven lower bound of its GDOP (`layout-opt atlas problems/atlas/atlas.yaml --out
# results/atlas`; write-up in results/atlas/README.md, rendered from README.template.md). The sphere and the
# cube have the design card's size a = 35 mm (the sweep's cells are compared), the board is the 80 x 50 mm board
# of problems/board-triaxial-12.yaml, the cylinders have radius 35 mm and height 2R (aspect h / (2R) = 1) or
# 4R (aspect 2), the two-board stack is that of problems/board-stack-triaxial-8.yaml without its holes and parts
# (two 60 x 40 mm boards, mid-planes 20 mm apart, a = 30 mm). Every random start is seeded from `seed` (recorded
# per cell).
name: atlas
description: "best layouts with proven lower bounds, N = 6..24: sphere, cube, board, two-board stack, cylinder; single, dual and triaxial units; models 6, 9, 11, 12"
base: {size: 0.035, objective: gdop}
search: {solver: ipopt, starts: 4, seed: 0, extra_starts: 8, explore: 0, explore_starts: 2, relax: 200}
families:
  - label: sphere-free-m6
    set: {units: single, axes: free, model: "6"}
    n: {from: 6, to: 24}
  - label: sphere-tangent-m6
    set: {units: single, axes: tangent, model: "6"}
    n: {from: 6, to: 24}
  - label: sphere-tangent-m11
    set: {units: single, axes: tangent, model: "11"}
    n: {from: 6, to: 24}
  - label: dual-tangent-m6
    set: {units: dual, axes: tangent, model: "6"}
    n: {from: 6, to: 24, step: 2}
  - label: dual-tangent-m9
    set: {units: dual, axes: tangent, model: "9"}
    n: {from: 6, to: 24, step: 2}
  - label: dual-tangent-m11
    set: {units: dual, axes: tangent, model: "11"}
    n: {from: 6, to: 24, step: 2}
  - label: triad-aligned-m6
    set: {units: triaxial, axes: aligned, model: "6"}
    n: {from: 9, to: 24, step: 3}
    note: "N = 6 (two triads) is left out: two points cannot resolve the angular acceleration about the line through them"
  - label: triad-free-m6
    set: {units: triaxial, axes: free, model: "6"}
    n: {from: 9, to: 24, step: 3}
  - label: triad-aligned-m12
    set: {units: triaxial, axes: aligned, model: "12"}
    n: {from: 6, to: 24, step: 3}
  - label: triad-free-m12
    set: {units: triaxial, axes: free, model: "12"}
    n: {from: 6, to: 24, step: 3}
  - label: cube-free-m6
    set: {mount: cube, units: single, axes: free, model: "6"}
    n: {from: 6, to: 24}
    search: {max_pieces: 3, explore: 24, explore_starts: 2, relax: 1}
  - label: model9-valid
    set: {units: single, axes: tangent, model: "9"}
    n: {from: 6, to: 24}
    search: {max_pieces: 6, explore: 150, explore_starts: 2, relax: 300}
  - label: cylinder-aspect1-m6
    set: {mount: cylinder, height: 0.07, units: single, axes: free, model: "6"}
    n: {from: 6, to: 24}
  - label: cylinder-aspect2-m6
    set: {mount: cylinder, height: 0.14, units: single, axes: free, model: "6"}
    n: {from: 6, to: 24}
  - label: board-free-m6
    set: {mount: plane, size: 0.04, half_width: 0.025, units: single, axes: free, model: "6"}
    n: {from: 6, to: 24}
  - label: board-triad-m6
    set: {mount: plane, size: 0.04, half_width: 0.025, units: triaxial, axes: aligned, model: "6"}
    n: {from: 9, to: 24, step: 3}
    note: "N = 6 (two triads) is left out: two points cannot resolve the angular acceleration about the line through them"
  - label: stack-free-m6
    set: {mount: stack, size: 0.03, spacing: 0.02, board: {outline: {rectangle: {center: [0, 0], size: [0.06, 0.04]}}}, units: single, axes: free, model: "6"}
    n: {from: 6, to: 24}
  - label: stack-triad-m6
    set: {mount: stack, size: 0.03, spacing: 0.02, board: {outline: {rectangle: {center: [0, 0], size: [0.06, 0.04]}}}, units: triaxial, axes: aligned, model: "6"}
    n: {from: 9, to: 24, step: 3}
    note: "N = 6 (two triads) is left out: two points cannot resolve the angular acceleration about the line through them"
readme: README.template.md
compare:
  table: ../../results/sweep/design-card/sweep.json
  families: {sphere-free: sphere-free-m6, sphere-tangent: sphere-tangent-m6, sphere-dual: dual-tangent-m6, triaxial: triad-aligned-m6, cube: cube-free-m6, model9-valid: model9-valid}
  column: gdop
