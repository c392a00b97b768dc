"""Candidate sites: choose n units among M given sites (each with its allowed axis sets), exactly.

The choice is mixed-integer; for small site lists it is solved *exactly* by enumeration: every
selection of m = N / k distinct sites, and for each chosen site one of its allowed axis sets, is
evaluated (vectorised in numpy from per-candidate information matrices I_c = H_c^T H_c, with
M = sum I_c, S = M_ff - M_fq M_qq^-1 M_qf the Schur complement of the nuisance block, and the squared
indices tr S_11^-1, tr S_22^-1, tr S^-1, the same definitions as :mod:`layout_opt.symbolic`). The
smallest objective over all selections is the global optimum over the site list, so the result is
exact (``proof: enumeration``) whether or not it reaches the closed-form bound of the continuous mount.
Selections are enumerated up to ``max_selections`` (an error above that: use the convex relaxation
:func:`layout_opt.relax.relax` for larger lists). Sites excluded by keep-out cones are removed
first, pairs closer than ``min_separation`` are never selected together, and under models 9 and 11
only candidates for which the model is exact are kept (exact filters).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout, observation_matrix, rate_coefficients
from .units import UNIT_SIZES

__all__ = ["SiteSet", "default_site_axes", "enumerate_sites", "optimal_sites", "SitesResult", "count_selections",
           "site_information", "unobservable"]

MAX_SELECTIONS = 2_000_000


def default_site_axes(units: str) -> tuple:
    """Allowed axis sets at a site without an ``axes`` list: the body axes / coordinate pairs / the body triad."""
    e = [tuple(map(float, v)) for v in np.eye(3)]
    if units == "single":
        return tuple((v,) for v in e)
    if units == "dual":
        return ((e[1], e[2]), (e[2], e[0]), (e[0], e[1]))
    return ((e[0], e[1], e[2]),)


@dataclass(frozen=True)
class SiteSet:
    """M sites: ``points`` ((x, y, z) [m], ...) and per site a tuple of allowed axis sets (each k unit axes)."""

    points: tuple[tuple[float, float, float], ...]
    axes: tuple[tuple[tuple[tuple[float, float, float], ...], ...], ...]

    @property
    def m(self) -> int:
        return len(self.points)

    def candidates(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(site index per candidate (C,), positions (C, 3), axes (C, k, 3)) of every (site, axis set)."""
        site, pos, ax = [], [], []
        for s, (p, sets) in enumerate(zip(self.points, self.axes, strict=True)):
            for a in sets:
                v = np.asarray(a, dtype=float)
                site.append(s)
                pos.append(p)
                ax.append(v / np.linalg.norm(v, axis=1, keepdims=True))
        return np.array(site), np.array(pos, dtype=float), np.array(ax, dtype=float)


def count_selections(sites: SiteSet, n_units: int) -> int:
    """Number of (distinct sites, one axis set each) selections, computed by a polynomial product."""
    poly = [1]  # coefficients of prod_s (1 + c_s t)
    for sets in sites.axes:
        c = len(sets)
        poly = [a + c * b for a, b in zip(poly + [0], [0] + poly, strict=True)]
    return poly[n_units] if n_units < len(poly) else 0


@dataclass(frozen=True)
class SitesResult:
    """The exact optimum over a site list: ``selection`` the candidate index per unit, ``sites`` the site
    index per unit, ``layout`` its layout (the site indices also in its file metadata, ``meta: {sites}``)."""

    selection: tuple[int, ...]  # candidate indices (one per unit)
    sites: tuple[int, ...]  # site index per unit
    traces_objective: float
    layout: Layout
    evaluated: int
    ties: int  # selections within 1e-9 (relative) of the optimum
    time_s: float
    proof: str = "enumeration"  # "enumeration" | "branch and bound" | "bound" (search stopped: a gap remains)
    lower_bound: float = math.nan  # proven lower bound of the objective over the site list (traces)
    root_bound: float | None = None  # the convex relaxation's bound before branching (traces)
    nodes: int = 0  # relaxations solved by the branch and bound


def _schur_traces(info: np.ndarray, p_unknowns: int) -> np.ndarray:
    """Squared (p_gdop, w_gdop, gdop) for a batch of information matrices (B, p, p); inf where singular."""
    m = info
    if p_unknowns > 6:
        mff, mfq, mqq = m[:, :6, :6], m[:, :6, 6:], m[:, 6:, 6:]
        with np.errstate(all="ignore"):
            s = mff - mfq @ np.linalg.pinv(mqq, hermitian=True) @ np.swapaxes(mfq, 1, 2)
    else:
        s = m
    out = np.full((m.shape[0], 3), np.inf)
    for col, sl in enumerate((slice(0, 3), slice(3, 6), slice(0, 6))):
        blk = s[:, sl, sl]
        ev = np.linalg.eigvalsh(blk)
        ok = ev[:, 0] > 1e-9 * np.maximum(ev[:, -1], 1e-300)
        with np.errstate(all="ignore"):
            out[ok, col] = np.sum(1.0 / ev[ok], axis=1)
    return out


def site_information(sites: SiteSet, units: str, size: float, model: str, *, keep_out: tuple = ()):
    """The candidates of a site list with their information, and which of them may be used.

    Returns
    -------
    site : (C,) int
        Site index of every candidate (site, axis set).
    pos : (C, 3) float
        Candidate positions [m].
    ax : (C, k, 3) float
        Candidate unit axes.
    keep : (C,) bool
        False for candidates inside a keep-out cone and, under models 9 and 11, for candidates whose rows
        are not exact for the model (its ignored terms must vanish).
    rows : (C, k, p) float
        Scaled observation rows of the model (p unknowns).
    infos : (C, p, p) float
        I_c = H_c^T H_c.
    """
    k = UNIT_SIZES[units]
    site, pos, ax = sites.candidates()
    keep = np.ones(len(site), dtype=bool)
    for direction, beta in keep_out:
        nv = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
        nrm = np.linalg.norm(pos, axis=1)
        ang = np.degrees(np.arccos(np.clip(pos @ nv / np.where(nrm > 0, nrm, 1.0), -1, 1)))
        keep &= ang >= beta
    lay = Layout(name="cand", size=size, positions=np.repeat(pos, k, axis=0), axes=ax.reshape(-1, 3))
    if model in ("9", "11"):  # keep only candidates for which the model is exact (its ignored terms vanish)
        q = rate_coefficients(lay.positions, lay.axes).reshape(len(site), k, 6) / size
        ur = np.einsum("ij,ij->i", lay.positions, lay.axes).reshape(len(site), k) / size
        exact = (np.all(np.abs(q[:, :, :3]) < 1e-9, axis=(1, 2)) if model == "9"
                 else np.all(np.abs(ur) < 1e-9, axis=1))
        keep &= exact
    rows = observation_matrix(lay, model).reshape(len(site), k, -1)
    infos = np.einsum("cki,ckj->cij", rows, rows)
    return site, pos, ax, keep, rows, infos


_TARGETS = {"p_gdop": (0, 1, 2), "w_gdop": (3, 4, 5), "gdop": (0, 1, 2, 3, 4, 5)}


def _combination(v: np.ndarray, names: list[str]) -> str:
    """A null direction as text: ``f_y``, or ``alpha_x - 0.5 f_y`` (largest component scaled to 1)."""
    v = v / v[int(np.argmax(np.abs(v)))]
    parts = []
    for c, nm in sorted(zip(v, names, strict=True), key=lambda t: -abs(t[0])):
        if abs(c) < 1e-6:
            continue
        mag = "" if abs(abs(c) - 1) < 1e-9 else f"{abs(c):.3g} "
        parts.append(("- " if c < 0 else "+ " if parts else "") + mag + nm)
    return " ".join(parts)


def unobservable(sites: SiteSet, units: str, size: float, model: str, objective: tuple[tuple[str, float], ...], *,
                 keep_out: tuple = ()) -> str | None:
    """Why no selection of the sites can have a finite objective, or None.

    The information of a selection is a sum of candidate informations, so it is below (Loewner order) the
    sum over every usable candidate, and so are the Schur complements over the nuisance block and their
    blocks. When the block an index inverts is singular for all the candidates together, it is singular for
    every selection: the null vectors name what no site observes.
    """
    from ..model import MODELS

    site, pos, ax, keep, rows, infos = site_information(sites, units, size, model, keep_out=keep_out)
    names = MODELS[model].unknowns
    if not np.any(keep):
        return "no candidate site is usable (keep-out cones" + (f" and model {model}'s exactness filter" if model in
                                                                ("9", "11") else "") + " remove every one)"
    total = infos[keep].sum(axis=0)
    p = total.shape[0]
    if p > 6:  # effective information of (f, alpha): the Schur complement of the nuisance block
        s_eff = total[:6, :6] - total[:6, 6:] @ np.linalg.pinv(total[6:, 6:], hermitian=True) @ total[6:, :6]
    else:
        s_eff = total
    for key, _ in objective:
        target = list(_TARGETS[key])
        blk = s_eff[np.ix_(target, target)]
        ev, vec = np.linalg.eigh((blk + blk.T) / 2)
        null = vec[:, ev <= 1e-9 * max(float(ev[-1]), 1e-300)]
        if null.shape[1]:
            lost = ", ".join(_combination(v, [names[i] for i in target]) for v in null.T)
            return (f"no selection of the {sites.m} sites observes {lost} (needed by {key}): the "
                    f"{int(np.sum(keep))} usable site/axis candidates together leave it unobserved under model "
                    f"{model}")
    return None


def enumerate_sites(sites: SiteSet, n: int, units: str, size: float, model: str,
                    objective: tuple[tuple[str, float], ...], *, min_separation: float | None = None,
                    keep_out: tuple = (), max_selections: int = MAX_SELECTIONS, batch: int = 20000,
                    name: str = "sites") -> SitesResult:
    """The exact optimum over the site list (see the module docstring); objective sum w_k index_k^2."""
    import time

    t0 = time.perf_counter()
    k = UNIT_SIZES[units]
    m_units = n // k
    site, pos, ax, keep, rows, infos = site_information(sites, units, size, model, keep_out=keep_out)
    p = infos.shape[1]
    weights = {"p_gdop": 0, "w_gdop": 1, "gdop": 2}
    w = np.zeros(3)
    for key, val in objective:
        w[weights[key]] += val
    # candidates grouped by site; enumerate site combinations, then axis-set products
    by_site: dict[int, list[int]] = {}
    for c in np.flatnonzero(keep):
        by_site.setdefault(int(site[c]), []).append(int(c))
    usable = sorted(by_site)
    far = None
    if min_separation is not None:
        pts = np.array([sites.points[s] for s in usable], dtype=float)
        far = np.linalg.norm(pts[:, None] - pts[None], axis=2) >= min_separation - 1e-12
    total = count_selections(sites, m_units)
    if total > max_selections:
        raise ValueError(f"{total} selections of {m_units} of the {sites.m} sites are too many for exact "
                         f"enumeration (limit {max_selections}); use fewer sites or axis sets")
    best_f, best_sel, evaluated, ties = math.inf, None, 0, 0
    buf: list[tuple[int, ...]] = []

    def flush() -> None:
        nonlocal best_f, best_sel, ties
        sel = np.array(buf)
        tr = _schur_traces(infos[sel].sum(axis=1), p)
        f = sum(tr[:, j] * w[j] for j in range(3) if w[j] > 0)
        f = np.where(np.isfinite(f), f, np.inf)
        i = int(np.argmin(f))
        if f[i] < best_f * (1 - 1e-9):
            best_f, best_sel = float(f[i]), tuple(int(v) for v in sel[i])
            ties = int(np.sum(f <= best_f * (1 + 1e-9)))
        elif math.isfinite(best_f):
            ties += int(np.sum(f <= best_f * (1 + 1e-9)))
        buf.clear()

    for combo in itertools.combinations(range(len(usable)), m_units):
        if far is not None and not all(far[a, b] for a, b in itertools.combinations(combo, 2)):
            continue
        for choice in itertools.product(*[by_site[usable[s]] for s in combo]):
            buf.append(choice)
            evaluated += 1
            if len(buf) >= batch:
                flush()
    if buf:
        flush()
    if best_sel is None:
        raise ValueError("no selection of the sites satisfies the constraints with a finite objective")
    sel = list(best_sel)
    chosen = tuple(int(site[c]) for c in sel)
    # the site indices go under the layout file's free ``meta:`` mapping (a top-level key would not load back)
    layout = Layout(name=name, size=size, positions=np.repeat(pos[sel], k, axis=0), axes=ax[sel].reshape(-1, 3),
                    meta={"status": "optimised", "source": "exact enumeration over the candidate sites",
                          "meta": {"sites": list(chosen)}})
    return SitesResult(selection=tuple(best_sel), sites=chosen, traces_objective=best_f, layout=layout,
                       evaluated=evaluated, ties=ties, time_s=time.perf_counter() - t0, lower_bound=best_f)


def _evaluator(infos: np.ndarray, objective: tuple[tuple[str, float], ...]):
    """(B, m) candidate indices -> (B,) objective sum w_k index_k^2 (inf where singular), as enumeration computes."""
    p = infos.shape[1]
    w = np.zeros(3)
    for key, val in objective:
        w[{"p_gdop": 0, "w_gdop": 1, "gdop": 2}[key]] += val

    def evaluate(sel: np.ndarray) -> np.ndarray:
        tr = _schur_traces(infos[sel].sum(axis=1), p)
        f = sum(tr[:, j] * w[j] for j in range(3) if w[j] > 0)
        return np.where(np.isfinite(f), f, np.inf)

    return evaluate


def optimal_sites(sites: SiteSet, n: int, units: str, size: float, model: str,
                  objective: tuple[tuple[str, float], ...], *, min_separation: float | None = None,
                  keep_out: tuple = (), max_selections: int = MAX_SELECTIONS, max_nodes: int = 20000,
                  name: str = "sites") -> SitesResult | None:
    """The optimum over the site list: exact enumeration up to ``max_selections``, branch and bound beyond.

    Past the enumeration limit :func:`layout_opt.relax.branch_and_bound_sites` searches the same selections
    with the convex relaxation as node bound (its safe dual value: see there); exhausted, the tree proves
    the selection optimal to 1e-9 (relative), ``proof = "branch and bound"``; stopped by ``max_nodes``,
    ``proof = "bound"`` and ``lower_bound`` is the smallest bound of the open nodes. None when no selection
    has a finite objective.
    """
    import time

    k = UNIT_SIZES[units]
    m_units = n // k
    if count_selections(sites, m_units) <= max_selections:
        try:
            return enumerate_sites(sites, n, units, size, model, objective, min_separation=min_separation,
                                   keep_out=keep_out, max_selections=max_selections, name=name)
        except ValueError as exc:
            if "no selection" in str(exc):
                return None
            raise
    from ..relax import branch_and_bound_sites

    t0 = time.perf_counter()
    site, pos, ax, keep, rows, infos = site_information(sites, units, size, model, keep_out=keep_out)
    usable = np.flatnonzero(keep)
    p = infos.shape[1]
    nuis = tuple(range(6, p))
    terms = tuple((float(wt), tuple(_TARGETS[key]) + nuis, len(_TARGETS[key])) for key, wt in objective)
    conflicts = None
    if min_separation is not None:
        pts = np.array(sites.points, dtype=float)
        conflicts = np.linalg.norm(pts[:, None] - pts[None], axis=2) < min_separation - 1e-12
        np.fill_diagonal(conflicts, False)
    evaluate = _evaluator(infos[usable], objective)
    res = branch_and_bound_sites(rows[usable], site[usable], sites.m, m_units, terms, evaluate,
                                 conflicts=conflicts, max_nodes=max_nodes)
    if res.selection is None:
        return None
    sel = [int(usable[c]) for c in res.selection]
    order = np.argsort([site[c] for c in sel], kind="stable")  # units in site order, as enumeration writes them
    sel = [sel[i] for i in order]
    chosen = tuple(int(site[c]) for c in sel)
    proof = "branch and bound" if res.proven else "bound"
    layout = Layout(name=name, size=size, positions=np.repeat(pos[sel], k, axis=0), axes=ax[sel].reshape(-1, 3),
                    meta={"status": "optimised", "source": f"{proof} over the candidate sites (convex relaxation "
                          "as node bound)", "meta": {"sites": list(chosen)}})
    return SitesResult(selection=tuple(sel), sites=chosen, traces_objective=res.value, layout=layout,
                       evaluated=res.evaluated, ties=0, time_s=time.perf_counter() - t0, proof=proof,
                       lower_bound=res.lower_bound, root_bound=res.root_bound, nodes=res.nodes)
