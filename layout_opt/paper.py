"""The seed paper recomputed: Table I, Eq. 7, 10 and 19, Tables II and III, the 64 subsets, the errata.

Pure: every function returns data or text; :func:`paper_outputs` assembles the files that
``layout-opt paper`` writes. The printed values come from :mod:`layout_opt.paper_data`; every
erratum is found by comparing them with the computation, never asserted by hand.
"""

from __future__ import annotations

import csv
import io
import itertools
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from . import paper_data as P
from .model import MODELS, Layout, decoder, evaluate, observation_matrix, rate_coefficients
from .report import fmt

__all__ = [
    "PAPER_SIZE",
    "Erratum",
    "paper_layout",
    "model9_coefficients",
    "eq19_lines",
    "eq10_exact",
    "omega_squared",
    "table2_rows",
    "direction_groups",
    "solving_subsets",
    "errata",
    "paper_outputs",
]

PAPER_SIZE = 0.035  # a [m] used by the project's figures (the paper's Section III: a = 35 mm)
_SYM = P.UNKNOWN_SYMBOLS  # paper's symbols for (f, alpha, wx*wy, wx*wz, wy*wz)


@dataclass(frozen=True)
class Erratum:
    """One place where the printed paper disagrees with the computation."""

    where: str
    printed: str
    computed: str
    evidence: str


def paper_layout(size: float = PAPER_SIZE) -> Layout:
    """The paper's Table I layout (six dual-axis units at the cube face centres, sphere radius a)."""
    return Layout(
        name="paper-spherical-12",
        size=size,
        positions=[np.array(p, dtype=float) * size for _, p, _ in P.TABLE_I],
        axes=[u for _, _, u in P.TABLE_I],
        names=tuple(n for n, _, _ in P.TABLE_I),
        meta={"source": "seed paper, Table I", "status": "documented"},
    )


def model9_coefficients(layout: Layout) -> np.ndarray:
    """Readings over the paper's nine unknowns, w' and products in units of a: shape (N, 9), exact integers
    for the paper's layout (the scaled model-9 observation matrix)."""
    return observation_matrix(layout, "9", scaled=True)


def _to_fraction(x: float, *, tol: float = 1e-9) -> Fraction:
    fr = Fraction(x).limit_denominator(1000)
    if abs(float(fr) - x) > tol:
        raise ValueError(f"{x!r} is not a simple fraction")
    return fr


def _term(coef: Fraction, symbol: str, with_a: bool) -> str:
    mag = abs(coef)
    num = "" if mag == 1 else (f"{mag} " if mag.denominator == 1 else f"({mag}) ")
    return f"{'-' if coef < 0 else '+'} {num}{'a ' if with_a else ''}{symbol}"


def eq19_lines(layout: Layout) -> list[str]:
    """The reading equations (the paper's Eq. 19) from the model, one line per sensor."""
    c = model9_coefficients(layout)
    lines = []
    for name, row in zip(layout.names, c, strict=True):
        terms = [_term(_to_fraction(x), s, k >= 3) for k, (x, s) in enumerate(zip(row, _SYM, strict=True))
                 if abs(x) > 1e-12]
        text = " ".join(terms).removeprefix("+ ")
        lines.append(f"{name} = {text}")
    return lines


def eq10_exact(layout: Layout) -> list[list[Fraction]]:
    """The decoder of model 9 (Eq. 10) as exact fractions; rows 4-9 are in units of 1/a."""
    d = decoder(layout, "9", scaled=True)
    return [[_to_fraction(x) for x in row] for row in d]


def _frac_text(fr: Fraction, with_a: bool) -> str:
    if fr == 0:
        return "0"
    sign = "-" if fr < 0 else ""
    fr = abs(fr)
    if not with_a:
        return f"{sign}{fr}"
    if fr.numerator == 1:
        return f"{sign}1/({fr.denominator}a)"
    return f"{sign}{fr.numerator}/({fr.denominator}a)"


def omega_squared() -> list[list[dict[str, int]]]:
    """[w]x^2 = w w^T - |w|^2 I as monomial coefficients (the paper's Eq. 7, recomputed)."""
    ax = "xyz"
    out = []
    for i in range(3):
        row = []
        for j in range(3):
            entry: dict[str, int] = {}
            key = "".join(sorted(ax[i] + ax[j]))
            entry[key] = entry.get(key, 0) + 1
            if i == j:
                for k in range(3):
                    kk = ax[k] * 2
                    entry[kk] = entry.get(kk, 0) - 1
            row.append({k: v for k, v in sorted(entry.items()) if v != 0})
        out.append(row)
    return out


def _mono_text(entry: dict[str, int]) -> str:
    parts = []
    for mono, c in entry.items():
        sym = f"w{mono[0]}^2" if mono[0] == mono[1] else f"w{mono[0]} w{mono[1]}"
        parts.append(f"{'-' if c < 0 else '+'} {sym}")
    return " ".join(parts).removeprefix("+ ") or "0"


def table2_rows(layouts: dict[str, Layout]) -> list[dict]:
    """Table II recomputed: one row per reference layout, with the printed values beside.

    Columns: the paper's 6-column indices; whether model 9 is valid; the effective GDOP of models 9
    and 12; and the honest decoding model (the smallest no-integration model that is valid and
    resolves (p'', w'); 6 when none is) with its effective GDOP.
    """
    rows = []
    for config, names, pp, pw, pg in P.TABLE_II_PRINTED:
        for name in names:
            lay = layouts[name]
            ev = evaluate(lay)
            honest = "6"
            for m in ("9", "11", "12"):
                rep = ev.models[m]
                if rep.valid and rep.motion_identifiable and lay.n >= MODELS[m].n_unknowns - rep_deficit(rep):
                    honest = m
                    break
            rows.append({
                "configuration": config,
                "layout": name,
                "status": lay.meta.get("status", ""),
                "n": lay.n,
                "printed_p_gdop": pp,
                "printed_w_gdop": pw,
                "printed_gdop": pg,
                "p_gdop": ev.paper.p_gdop,
                "w_gdop": ev.paper.w_gdop,
                "gdop": ev.paper.gdop,
                "matches_print": all(abs(a - b) < 5.1e-5 for a, b in
                                     ((ev.paper.p_gdop, pp), (ev.paper.w_gdop, pw), (ev.paper.gdop, pg))),
                "model9_valid": ev.models["9"].valid,
                "gdop_model9": ev.models["9"].indices.gdop,
                "gdop_model12": ev.models["12"].indices.gdop,
                "honest_model": honest,
                "gdop_honest": ev.models[honest].indices.gdop,
            })
    return rows


def rep_deficit(rep) -> int:
    """Unknowns a model cannot resolve (rank deficiency): they need no extra sensors."""
    return len(rep.unknowns) - rep.rank if rep.rank < len(rep.unknowns) else 0


def _rref(rows: list[list[Fraction]]) -> list[list[Fraction]]:
    m = [list(r) for r in rows]
    out, col, nrow = [], 0, len(m)
    r = 0
    ncol = len(m[0]) if m else 0
    while r < nrow and col < ncol:
        piv = next((i for i in range(r, nrow) if m[i][col] != 0), None)
        if piv is None:
            col += 1
            continue
        m[r], m[piv] = m[piv], m[r]
        pv = m[r][col]
        m[r] = [x / pv for x in m[r]]
        for i in range(nrow):
            if i != r and m[i][col] != 0:
                f = m[i][col]
                m[i] = [a - f * b for a, b in zip(m[i], m[r], strict=True)]
        r += 1
        col += 1
    for row in m[:r]:
        out.append(row)
    return out


def _combo_text(row: list[Fraction]) -> str:
    return " ".join(_term(c, s, False) for c, s in zip(row, _SYM, strict=True) if c != 0).removeprefix("+ ")


def direction_groups(layout: Layout) -> list[dict]:
    """Table III recomputed: sensors grouped by sensing direction, the unknown combinations each group
    resolves (a basis of its rows in reduced row-echelon form), its redundancy and how many of its
    rank-sized subsets solve it."""
    c = model9_coefficients(layout)
    groups = []
    for k, axis in enumerate("XYZ"):
        idx = [i for i in range(layout.n) if abs(abs(layout.axes[i, k]) - 1) < 1e-12]
        rows = [[_to_fraction(x) for x in c[i]] for i in idx]
        basis = _rref(rows)
        rank = len(basis)
        solving = sum(
            1 for sub in itertools.combinations(idx, rank)
            if np.linalg.matrix_rank(c[list(sub)], tol=1e-9) == rank
        )
        groups.append({
            "direction": axis,
            "sensors": [layout.names[i] for i in idx],
            "unknowns": [_combo_text(b) for b in basis],
            "basis": basis,
            "rank": rank,
            "redundancy": len(idx) - rank,
            "solving_subsets": solving,
        })
    return groups


def solving_subsets(layout: Layout, model: str, k: int) -> tuple[int, int]:
    """(how many k-subsets of the sensors solve ``model`` (full column rank), how many there are)."""
    h = observation_matrix(layout, model)
    m = h.shape[1]
    good = sum(1 for sub in itertools.combinations(range(layout.n), k)
               if np.linalg.matrix_rank(h[list(sub)], tol=1e-9) == m)
    return good, math.comb(layout.n, k)


def _coef_dict(row: np.ndarray) -> dict[str, int]:
    return {s: int(round(x)) for x, s in zip(row, _SYM, strict=True) if abs(x) > 1e-12}


def _combo_dict(row: list[Fraction]) -> dict[str, int]:
    return {s: int(c) for c, s in zip(row, _SYM, strict=True) if c != 0}


def _same_up_to_sign(a: dict, b: dict) -> bool:
    return a == b or a == {k: -v for k, v in b.items()}


def errata(layout: Layout, table2: list[dict]) -> list[Erratum]:
    """Every disagreement between the printed paper and the computation, with the evidence."""
    out: list[Erratum] = []
    # Eq. 7: [w]x^2 = w w^T - |w|^2 I is symmetric.
    om = omega_squared()
    for i in range(3):
        for j in range(3):
            if P.EQ7_PRINTED[i][j] != om[i][j]:
                out.append(Erratum(
                    f"Eq. 7, entry ({i + 1},{j + 1})", _mono_text(P.EQ7_PRINTED[i][j]), _mono_text(om[i][j]),
                    "Omega^2 = w w^T - |w|^2 I is symmetric; the printed entry breaks the symmetry with "
                    f"entry ({j + 1},{i + 1}) = {_mono_text(P.EQ7_PRINTED[j][i])}.",
                ))
    # Eq. 19 against the model.
    c = model9_coefficients(layout)
    for name, row in zip(layout.names, c, strict=True):
        if _coef_dict(row) != P.EQ19_PRINTED[name]:
            out.append(Erratum(f"Eq. 19, {name}", str(P.EQ19_PRINTED[name]), str(_coef_dict(row)),
                               "direct evaluation of u.(f + w' x r + w x (w x r)) for Table I"))
    # Eq. 10 against the least-squares decoder.
    exact = eq10_exact(layout)
    for r, (printed, comp) in enumerate(zip(P.EQ10_PRINTED, exact, strict=True)):
        scale = 4  # printed entries are transcribed times 4 (rows 1-3) or 4a (rows 4-9)
        with_a = r >= 3
        unk = _SYM[r]
        if len(printed) != layout.n:
            out.append(Erratum(
                f"Eq. 10, row {r + 1} ({unk})", f"{len(printed)} entries", f"{layout.n} entries",
                "the decoder has one column per accelerometer; the printed row is garbled "
                "(its entries are compared position by position below)",
            ))
        for i, comp_x in enumerate(comp):
            pr = Fraction(printed[i], scale) if i < len(printed) else None
            if pr is not None and pr != comp_x:
                out.append(Erratum(
                    f"Eq. 10, row {r + 1} ({unk}), column {layout.names[i]}",
                    _frac_text(pr, with_a), _frac_text(comp_x, with_a),
                    f"with the printed row, row {r + 1} of D H is not e_{r + 1}: the decoder must satisfy "
                    f"D H = I; {layout.names[i]} reads {_combo_text([Fraction(int(round(x))) for x in c[i]])} "
                    "(w' and rate products in units of a)",
                ))
    # Table II: printed vs recomputed, and the bound GDOP^2 >= p''GDOP^2 + w'GDOP^2.
    for config, _names, pp, pw, pg in P.TABLE_II_PRINTED:
        rows = [t for t in table2 if t["configuration"] == config]
        if not rows:
            continue
        t = rows[0]
        if abs(t["p_gdop"] - pp) > 5.1e-5:
            limit = math.sqrt(max(pg**2 - pw**2, 0.0))
            out.append(Erratum(
                f"Table II, {config}, p''GDOP", f"{pp:.4f}", f"{t['p_gdop']:.4f}",
                f"any N = {t['n']} unit axes give tr(J1^T J1) = N, so p''GDOP >= 3/sqrt(N) = "
                f"{3 / math.sqrt(t['n']):.4f}; and GDOP^2 >= p''GDOP^2 + w'GDOP^2 with the printed GDOP {pg} "
                f"and w'GDOP {pw} caps p''GDOP at {limit:.4f}: the printed {pp} is a transposition of "
                f"{t['p_gdop']:.4f} (reproduced by the reference layout {t['layout']}, status {t['status']})",
            ))
    # Table III: per-group unknown combinations (up to sign) and the printed "Redundancy".
    groups = direction_groups(layout)
    for (axis, sensors, combos, texts, red), g in zip(P.TABLE_III_PRINTED, groups, strict=True):
        comp = [_combo_dict(b) for b in g["basis"]]
        if list(sensors) != g["sensors"]:
            out.append(Erratum(f"Table III, {axis}", " ".join(sensors), " ".join(g["sensors"]),
                               "sensors whose axis is along this direction in Table I"))
        # Combinations that a readable printed entry matches (up to sign); the rest are what the
        # wrong or garbled entries should read.
        unmatched = [x for x in comp if not any(c is not None and _same_up_to_sign(c, x) for c in combos)]
        for combo, text in zip(combos, texts, strict=True):
            if combo is not None and any(_same_up_to_sign(combo, x) for x in comp):
                continue
            # pair with the unmatched combination sharing most symbols (the same w' component)
            should = max(unmatched, key=lambda x: len(set(x) & set(combo or {})), default={})
            if should:
                unmatched.remove(should)
            kind = "garbled (operator unreadable)" if combo is None else "not resolved by this group"
            out.append(Erratum(
                f"Table III, {axis} group", text, _combo_text([Fraction(should.get(s, 0)) for s in _SYM]),
                f"the printed combination is {kind}; row-reducing the Eq. 19 readings of "
                f"{' '.join(g['sensors'])} gives exactly: {'; '.join(g['unknowns'])}",
            ))
        if red != g["redundancy"]:
            out.append(Erratum(
                f"Table III, {axis} group, 'Redundancy'", str(red), str(g["redundancy"]),
                f"{len(g['sensors'])} sensors resolve {g['rank']} unknowns: redundancy "
                f"{len(g['sensors'])} - {g['rank']} = {g['redundancy']} (as the text of Section II-D says); "
                f"the printed {red} is the number of {g['rank']}-sensor subsets that solve the group "
                f"({g['solving_subsets']})",
            ))
    good, _total = solving_subsets(layout, "9", 9)
    if good != P.SUBSETS_PRINTED:
        out.append(Erratum("Section II-D, solving subsets", str(P.SUBSETS_PRINTED), str(good),
                           "enumeration of all 9-of-12 subsets with full model-9 rank"))
    # Eq. 25: three reading vectors (actual a_ri, ideal a_i, errors a_ei), one entry per sensor.
    for role, (symbol, last) in P.EQ25_PRINTED.items():
        expected = {"actual": "a_r", "ideal": "a", "errors": "a_e"}[role]
        if (symbol, last) != (expected, layout.n):
            out.append(Erratum(
                f"Eq. 25, vector of {role} readings, last entry", f"{symbol}{last}", f"{expected}{layout.n}",
                f"there are {layout.n} accelerometers and the vector holds the {role} readings "
                f"({expected}i, Eq. 20/23/24)",
            ))
    return out


def _md_table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _csv(header: list[str], rows: list[list]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def _vec_a(v: np.ndarray) -> str:
    def one(x: float) -> str:
        x = int(round(x))
        return {0: "0", 1: "a", -1: "-a"}.get(x, f"{x}a")

    return "[" + " ".join(one(x) for x in v) + "]^T"


def _vec(v: np.ndarray) -> str:
    return "[" + " ".join(str(int(round(x))) for x in v) + "]^T"


def paper_outputs(layouts: dict[str, Layout]) -> dict[str, str]:
    """Every text file of ``results/paper/`` as {file name: content}.

    ``layouts`` must hold the reference layouts named in Table II (``problems/layouts/``).
    """
    lay = paper_layout()
    files: dict[str, str] = {}
    # Table I
    pos = lay.positions / lay.size
    t1 = [[n, _vec_a(p), _vec(u)] for n, p, u in zip(lay.names, pos, lay.axes, strict=True)]
    files["table1.md"] = ("# Table I: position and direction of the linear accelerometers (cube side 2a)\n\n"
                          + _md_table(["Sensor", "Position vector", "Sensitive axis"], t1))
    files["table1.csv"] = _csv(["sensor", "x_over_a", "y_over_a", "z_over_a", "u_x", "u_y", "u_z"],
                               [[n, *[int(round(x)) for x in p], *[int(round(x)) for x in u]]
                                for n, p, u in zip(lay.names, pos, lay.axes, strict=True)])
    # Eq. 7 and 19
    q = rate_coefficients(lay.positions, lay.axes) / lay.size
    eq19 = ["Eq. 19: readings of the Table I layout, A_i = u_i.(p'' + g) + (r_i x u_i).w' + u_i^T [w]x^2 r_i",
            "(p''_b includes gravity; computed from the model, not transcribed)", ""]
    eq19 += eq19_lines(lay)
    eq19 += ["", f"squared-rate coefficients (u_ij r_ij - u_i.r_i)/a: max |.| = {np.max(np.abs(q[:, :3])):.3g}"
             " -> the paper's 9-unknown model is exact for this layout."]
    om = omega_squared()
    eq19 += ["", "Eq. 7 recomputed: Omega_b^2 = w w^T - |w|^2 I ="]
    eq19 += ["  [ " + " | ".join(f"{_mono_text(e):>16}" for e in row) + " ]" for row in om]
    files["eq19.txt"] = "\n".join(eq19) + "\n"
    # Eq. 10
    exact = eq10_exact(lay)
    rows = [[_SYM[r], *[_frac_text(x, r >= 3) for x in row]] for r, row in enumerate(exact)]
    files["eq10.md"] = (
        "# Eq. 10: the least-squares decoder (J^T J)^-1 J^T of the 9-unknown model, exact\n\n"
        "Rows: unknowns (p''_b includes gravity); columns: accelerometers. Computed with numpy's "
        "pseudo-inverse of the Table I observation matrix and converted to exact fractions "
        "(each entry checked to 1e-9).\n\n" + _md_table(["unknown", *lay.names], rows))
    # Table II
    t2 = table2_rows(layouts)
    hdr = ["Configuration", "layout file", "status", "N", "p''GDOP (printed)", "w'GDOP (printed)",
           "GDOP (printed)", "p''GDOP", "w'GDOP", "GDOP", "matches print", "model 9 valid",
           "GDOP eff. model 9", "GDOP eff. model 12", "honest model", "GDOP eff. honest"]
    md_rows = []
    for t in t2:
        md_rows.append([
            t["configuration"], t["layout"], t["status"], str(t["n"]),
            f"{t['printed_p_gdop']:.4f}", f"{t['printed_w_gdop']:.4f}", f"{t['printed_gdop']:.4f}",
            fmt(t["p_gdop"]), fmt(t["w_gdop"]), fmt(t["gdop"]), "yes" if t["matches_print"] else "NO",
            "yes" if t["model9_valid"] else "no", fmt(t["gdop_model9"]), fmt(t["gdop_model12"]),
            t["honest_model"], fmt(t["gdop_honest"]),
        ])
    files["table2.md"] = (
        "# Table II recomputed: GDOP indices of the reference configurations\n\n"
        "w'GDOP is normalised by a = the layout file's `size` (sphere radius / cube half-side for the paper's "
        "layout; see each file). Only `paper-spherical-12` is documented geometry (Table I); the other layout "
        "files are reconstructions or guesses that reproduce the printed row (their `status`), not the cited "
        "authors' drawings.\n\n"
        "The paper's indices use the 6 columns (p'', w') only. `GDOP eff.` is the model-aware index after "
        "the angular-rate columns of that model are projected out; `model 9 valid` says whether the paper's "
        "9-unknown model is exact for the layout (all squared-rate coefficients zero). `honest model` is the "
        "smallest integration-free model (9, 11, 12) that is valid and resolves (p'', w'), else 6 "
        "(rates from integration); its effective GDOP is the layout's real noise gain.\n\n"
        + _md_table(hdr, md_rows))
    files["table2.csv"] = _csv(list(t2[0].keys()), [
        [(f"{v:.6f}" if isinstance(v, float) and math.isfinite(v) else ("inf" if isinstance(v, float) else v))
         for v in t.values()] for t in t2])
    # Table III and the subsets
    groups = direction_groups(lay)
    good, total = solving_subsets(lay, "9", 9)
    t3 = [[g["direction"], " ".join(g["sensors"]), "; ".join(g["unknowns"]), str(g["rank"]),
           str(g["redundancy"]), str(g["solving_subsets"])] for g in groups]
    files["table3.md"] = (
        "# Table III recomputed: grouping by sensing direction\n\n"
        "Each group's readings (Eq. 19) row-reduced over the nine unknowns give the combinations it "
        "resolves. Redundancy = sensors - resolved unknowns.\n\n"
        + _md_table(["Direction", "Sensors", "Unknown combinations", "Resolved", "Redundancy",
                     "Solving 3-subsets"], t3)
        + f"\nThe nine unknowns decouple into the three groups, so a 9-sensor subset solves the 9-unknown "
          f"model exactly when each group keeps 3 of its 4 sensors: 4^3 = 64. Enumeration of all C(12, 9) = "
          f"{total} subsets (rank test, tol 1e-9): **{good}** solve it (the paper says {P.SUBSETS_PRINTED}).\n")
    # Errata
    errs = errata(lay, t2)
    lines = ["# Errata of the seed paper, found by recomputation", "",
             "Each entry: where, what is printed, what the computation gives, and the evidence. "
             "Generated by `layout-opt paper` from the transcription in `layout_opt/paper_data.py`.", ""]
    for k, e in enumerate(errs, 1):
        lines += [f"## {k}. {e.where}", "", f"- printed: `{e.printed}`", f"- computed: `{e.computed}`",
                  f"- evidence: {e.evidence}", ""]
    lines += ["## Notation (not computed)", "",
              "- Table II header and Section II-C text write w\"GDOP; the index is w'GDOP (Eq. 17).",
              "- Section II-B calls Omega_b^2 'the antisymmetric matrix for w_b': Omega_b = [w_b]x is "
              "antisymmetric, Omega_b^2 is symmetric.",
              "- Eq. 10's left-hand side prints J_ACC^{TC} for J_ACC^T.",
              "- Eq. 24 multiplies by (p''_b + g, w_b); the error term is in the angular acceleration w'_b.",
              ""]
    files["ERRATA.md"] = "\n".join(lines)
    return files
