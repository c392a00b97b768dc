"""The optimal set of the paper's problem, computed (the numbers of results/optimal-set/README.md).

``run`` (= :func:`optimal_set_facts`) returns them as a JSON-able dict; run
``python -m layout_opt.studies.optimal_set`` to print them as JSON (that output is committed as
``results/optimal-set/facts.json``); ``tests/test_optimize_optimal_set.py`` checks the same facts.

Facts computed:

* model 9: every face-point pattern (orbit representative) with its model-9 GDOP, which does not
  depend on the in-plane angles (see ``angle_invariance``); the unique best pattern;
* the optimiser's model-9 best layout against the paper's, with and without axes (``compare``);
* the in-plane angle: spread of every model's GDOP over random angles at the face centres, and the
  two O_h-symmetric members (angle 0 = axes along the body axes, and 45 degrees);
* model 6: every start's optimum has M = J^T J = 4 I_6; its mounting points satisfy sum r^ = 0 and
  sum r^ r^T = 2 I (that is what A = D = 4 I, B = 0 means for dual units); how many are the
  octahedron (positions-only equivalent to the paper's); and the twisted-prism family.
"""

from __future__ import annotations

import math

import numpy as np

from ..compare import compare_layouts
from ..config.layout_file import load_layout
from ..geometry import FacePattern, SphereParameterisation, face_patterns
from ..model import Layout, evaluate_model, observation_matrix, six_columns
from ..optimize import optimize
from ..problem import DesignProblem

__all__ = ["run", "optimal_set_facts", "prism_layout"]

_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z")


def prism_layout(twist_deg: float, *, size: float = 0.035) -> Layout:
    """Six dual tangent units at two triangles z = +-a/sqrt(3), the upper one twisted by ``twist_deg``.

    sum r^ = 0 and sum r^ r^T = 2 I for every twist (each triangle gives (3/2)(1 - h^2) I_2 + 3 h^2 e_z e_z^T
    with h^2 = 1/3), so every member is a model-6 optimum; twist 60 degrees is the octahedron.
    """
    h = 1 / math.sqrt(3)
    rho = math.sqrt(1 - h * h)
    pts = []
    for z, off in ((h, math.radians(twist_deg)), (-h, 0.0)):
        for k in range(3):
            ang = off + 2 * math.pi * k / 3
            pts.append([rho * math.cos(ang), rho * math.sin(ang), z])
    param = SphereParameterisation(12, size, "dual", "tangent")
    theta = np.concatenate([np.r_[p, 0.3, -0.7, 0.5] for p in pts])
    return param.layout(param.normalise(theta), name=f"prism-{twist_deg:g}")


def _cmp(a: Layout, b: Layout, positions_only: bool) -> dict:
    al = compare_layouts(a, b, positions_only=positions_only)
    return {"equivalent": bool(al.equivalent), "residual": float(al.residual)}


def optimal_set_facts(*, starts: int = 20, seed: int = 0, paper_path: str = "problems/layouts/paper-spherical-12.yaml"
                      ) -> dict:
    """All the facts of the write-up as a JSON-able dict (deterministic for given starts and seed)."""
    paper = load_layout(paper_path)
    out: dict = {"paper_layout": paper_path, "starts": starts, "seed": seed}

    # -- model 9: the patterns -------------------------------------------------------------------------
    rng = np.random.default_rng(seed)
    table = []
    for pts in face_patterns(6):
        pat = FacePattern(points=pts, size=0.035)
        rep = evaluate_model(pat.layout(pat.random(rng)), "9")
        six = evaluate_model(pat.layout(pat.random(rng)), "6").indices.gdop
        table.append({"points": " ".join(_NAMES[c] for c in pts), "gdop_model9": rep.indices.gdop,
                      "gdop_model6": six, "valid": rep.valid})
    table.sort(key=lambda r: (r["gdop_model9"], r["points"]))
    out["model9_patterns"] = table

    p9 = DesignProblem(name="paper-sphere-dual-12", n=12, size=0.035, units="dual", axes="tangent", model="9")
    # ipopt, as problems/paper-sphere-dual-12*.yaml name it: the facts are about the layouts those runs return
    res9 = optimize(p9, solver="ipopt", starts=starts, seed=seed)
    best9 = res9.best_layout
    out["model9_optimiser"] = {
        "best_gdop": res9.best.objective,
        "certified": res9.certified,
        "reached_bound": res9.success_count,
        "best_piece": res9.best.piece,
        "vs_paper_positions_only": _cmp(best9, paper, True),
        "vs_paper_with_axes": _cmp(best9, paper, False),
        "indices_equal_to_paper": {
            m: [evaluate_model(best9, m).indices.gdop, evaluate_model(paper, m).indices.gdop]
            for m in ("6", "9", "11", "12")
        },
    }

    # -- the in-plane angle ----------------------------------------------------------------------------
    pat = FacePattern(points=(0, 1, 2, 3, 4, 5), size=0.035)
    base = pat.layout(pat.random(rng))
    spread = {}
    gram_dev = 0.0
    for m in ("6", "9", "11", "12"):
        vals = []
        h0 = observation_matrix(base, m)
        for _ in range(200):
            lay = pat.layout(pat.random(rng))
            vals.append(evaluate_model(lay, m).indices.gdop)
            h = observation_matrix(lay, m)
            gram_dev = max(gram_dev, float(np.max(np.abs(h.T @ h - h0.T @ h0))))
        spread[m] = {"min": min(vals), "max": max(vals)}
    aligned = pat.layout(np.tile([1.0, 0.0], 6), name="faces-aligned")
    diag = pat.layout(np.tile([1.0, 1.0], 6) / math.sqrt(2), name="faces-45deg")
    out["angle_invariance"] = {
        "random_angle_draws": 200,
        "gdop_range_by_model": spread,
        "max_abs_change_of_HtH": gram_dev,
        "axes_along_body_axes_vs_paper": _cmp(aligned, paper, False),
        "axes_at_45deg_vs_paper": _cmp(diag, paper, False),
        "axes_at_45deg_gdop_model9": evaluate_model(diag, "9").indices.gdop,
    }

    # -- model 6: the larger family --------------------------------------------------------------------
    p6 = DesignProblem(name="paper-sphere-dual-12-model6", n=12, size=0.035, units="dual", axes="tangent",
                       model="6")
    res6 = optimize(p6, solver="ipopt", starts=starts, seed=seed)
    param = p6.sphere_param()
    m_dev = s1 = s2 = 0.0
    octa = 0
    model9_valid = 0
    for s in res6.starts:
        lay = param.layout(np.array(s.theta))
        j = six_columns(lay)
        m_dev = max(m_dev, float(np.max(np.abs(j.T @ j - 4 * np.eye(6)))))
        r = lay.positions[::2] / lay.size
        s1 = max(s1, float(np.max(np.abs(r.sum(axis=0)))))
        s2 = max(s2, float(np.max(np.abs(r.T @ r - 2 * np.eye(3)))))
        octa += compare_layouts(lay, paper, positions_only=True).equivalent
        model9_valid += evaluate_model(lay, "9").valid
    out["model6_optimiser"] = {
        "best_gdop": res6.best.objective,
        "certified": res6.certified,
        "reached_bound": res6.success_count,
        "max_abs_M_minus_4I": m_dev,
        "max_abs_sum_rhat": s1,
        "max_abs_sum_rhat_rhatT_minus_2I": s2,
        "starts_whose_points_are_the_octahedron": int(octa),
        "starts_valid_for_model9": int(model9_valid),
        "paper_M_minus_4I": float(np.max(np.abs(six_columns(paper).T @ six_columns(paper) - 4 * np.eye(6)))),
    }
    prisms = []
    for tw in (0.0, 20.0, 40.0, 60.0):
        lay = prism_layout(tw)
        prisms.append({"twist_deg": tw, "gdop_model6": evaluate_model(lay, "6").indices.gdop,
                       "positions_vs_paper": _cmp(lay, paper, True)})
    out["prism_family"] = prisms
    return out


run = optimal_set_facts  # the study's entry point (run(...) -> data), under its descriptive name too


if __name__ == "__main__":  # pragma: no cover - the generator of results/optimal-set/facts.json
    from ..io import dump_json

    print(dump_json(optimal_set_facts()), end="")
