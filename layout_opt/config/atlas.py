"""The atlas YAML: families of problems over ranges of N, how each is searched, and the write-up template.

::

    name: atlas
    description: ...
    base: {size: 0.035, objective: gdop}    # problem keys shared by every family (or a problem file path)
    search:                                 # defaults for every family (layout_opt.atlas.cell.SearchSettings)
      solver: ipopt
      starts: 4          # stage 1: optimize(problem, starts, seed) - the sweep's computation
      seed: 0
      max_pieces: 3      # pieces in stage 1 (omit: the problem's own max_pieces)
      extra_starts: 8    # one-piece problems not certified: more starts (seed derived from seed)
      explore: 0         # branch and bound: local searches on leaves that are pieces
      explore_starts: 2  # seeded starts per local search
      relax: 200         # branch and bound: relaxations solved (root included)
      options: {}        # solver options
    families:
      - label: board-free-m6                # becomes part of each problem's name
        set: {mount: plane, size: 0.04, half_width: 0.025, units: single, axes: free, model: "6"}
        n: {from: 6, to: 24}                # every N in the range that can be posed (others are listed as skipped)
        # n: [6, 8, 10]                     # or a list: each must be posable
        search: {relax: 400}                # optional overrides of the defaults
        note: "..."                         # optional free text (the write-up may quote it)
    readme: README.template.md              # optional: rendered into README.md of the output (relative path)
    compare:                                # optional: a reference table the write-up compares with
      table: ../../results/sweep/design-card/sweep.json   # CSV, or JSON with rows: family, n and the column
      families: {sphere-free: sphere-free-m6}             # reference family -> atlas family
      column: gdop

Every error is one :class:`~layout_opt.errors.InputError` line naming the file and the key path.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from ..errors import InputError
from .common import read_yaml_mapping, validate_model

__all__ = ["AtlasFile", "load_atlas", "atlas_from_mapping", "MAX_CELLS"]

MAX_CELLS = 5000
MAX_N = 200


class _Search(BaseModel):
    model_config = ConfigDict(extra="forbid")

    solver: str | None = None
    starts: int | None = Field(default=None, ge=1, le=10_000)
    seed: int | None = Field(default=None, ge=0, le=2**32 - 1)
    max_pieces: int | None = Field(default=None, ge=1, le=10_000_000)
    extra_starts: int | None = Field(default=None, ge=0, le=10_000)
    explore: int | None = Field(default=None, ge=0, le=10_000_000)
    explore_starts: int | None = Field(default=None, ge=1, le=10_000)
    relax: int | None = Field(default=None, ge=0, le=10_000_000)
    options: dict[str, Any] | None = None


class _Range(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)

    from_: int = Field(alias="from", ge=1, le=MAX_N)
    to: int = Field(ge=1, le=MAX_N)
    step: int = Field(default=1, ge=1, le=MAX_N)


class _Family(BaseModel):
    model_config = ConfigDict(extra="forbid")

    label: str = Field(min_length=1, max_length=80)
    set: dict[str, Any] = Field(default_factory=dict)
    n: list[int] | _Range
    search: _Search = Field(default_factory=_Search)
    note: str = ""

    @field_validator("label")
    @classmethod
    def _label(cls, v: str) -> str:
        if not all(c.isalnum() or c in "-_." for c in v):
            raise ValueError(f"a label is letters, digits and - _ . only (it names files), got {v!r}")
        return v

    @field_validator("n", mode="before")
    @classmethod
    def _n(cls, v: Any) -> Any:
        if isinstance(v, list) and not v:
            raise ValueError("expected at least one N")
        if isinstance(v, list) and any(isinstance(x, int) and not 1 <= x <= MAX_N for x in v):
            raise ValueError(f"every N must be between 1 and {MAX_N}")
        return v


class _Compare(BaseModel):
    model_config = ConfigDict(extra="forbid")

    table: str
    families: dict[str, str] = Field(min_length=1)
    column: str = "gdop"


class AtlasFile(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = Field(min_length=1, max_length=80)
    description: str = ""
    base: str | dict[str, Any] = Field(default_factory=dict)
    search: _Search = Field(default_factory=_Search)
    families: list[_Family] = Field(min_length=1)
    readme: str | None = None
    compare: _Compare | None = None

    @field_validator("name")
    @classmethod
    def _name(cls, v: str) -> str:
        return _Family._label(v)


def atlas_from_mapping(data: dict[str, Any], *, file: str | None = None, base_dir: Path | None = None):
    """Validate an atlas mapping and build every cell (:class:`~layout_opt.atlas.AtlasSpec`)."""
    from ..atlas import AtlasSpec, FamilyInfo
    from ..atlas.cell import AtlasCell, SearchSettings
    from .problem import problem_from_mapping

    spec: AtlasFile = validate_model(AtlasFile, data, file=file)  # type: ignore[assignment]
    if isinstance(spec.base, str):
        base = read_yaml_mapping((base_dir or Path(".")) / spec.base, what="problem")
    else:
        base = dict(spec.base)
    base = {k: v for k, v in base.items() if k not in ("references", "solver", "name", "description", "n")}
    labels = [f.label for f in spec.families]
    dup = sorted({x for x in labels if labels.count(x) > 1})
    if dup:
        raise InputError(f"family labels must be unique, {dup[0]!r} repeats", file=file, key="families")
    defaults = SearchSettings()
    cells, skipped, families = [], [], []
    for fi, fam in enumerate(spec.families):
        merged = {k: v for k, v in spec.search.model_dump().items() if v is not None}
        merged.update({k: v for k, v in fam.search.model_dump().items() if v is not None})
        opts = merged.pop("options", {}) or {}
        try:
            settings = SearchSettings(**{**{k: getattr(defaults, k) for k in ("solver", "starts", "seed",
                                                                               "max_pieces", "extra_starts",
                                                                               "explore", "explore_starts",
                                                                               "relax")},
                                         **merged, "options": tuple(sorted(opts.items()))})
        except TypeError as exc:  # pragma: no cover - the schema forbids unknown keys
            raise InputError(str(exc), file=file, key=f"families[{fi}].search") from None
        if isinstance(fam.n, list):
            ns, explicit = list(fam.n), True
        else:
            if fam.n.to < fam.n.from_:
                raise InputError(f"the range is empty: from {fam.n.from_} to {fam.n.to}", file=file,
                                 key=f"families[{fi}].n")
            ns, explicit = list(range(fam.n.from_, fam.n.to + 1, fam.n.step)), False
        families.append(FamilyInfo(label=fam.label, note=fam.note, settings=dict(fam.set)))
        for n in ns:
            mapping = {**base, **fam.set, "n": n, "name": f"{spec.name}-{fam.label}-n{n}",
                       "solver": {"name": settings.solver, "options": opts}}
            try:
                problem, _ = problem_from_mapping(mapping, file=None)
            except InputError as exc:
                if explicit:
                    raise InputError(f"family {fam.label!r}, n = {n}: {exc}", file=file,
                                     key=f"families[{fi}]") from None
                skipped.append((fam.label, n, str(exc)))
                continue
            cells.append(AtlasCell(index=len(cells), family=fam.label, n=n, problem=problem, search=settings))
            if len(cells) > MAX_CELLS:
                raise InputError(f"more than {MAX_CELLS} cells", file=file, key="families")
    if not cells:
        raise InputError("no family has a problem that can be posed", file=file, key="families")
    readme = None
    if spec.readme is not None:
        path = (base_dir or Path(".")) / spec.readme
        try:
            readme = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise InputError(f"cannot read the write-up template {spec.readme!r} ({exc.strerror})", file=file,
                             key="readme") from None
    comparison = None
    if spec.compare is not None:
        comparison = _reference(spec.compare, labels, file=file, base_dir=base_dir)
    return AtlasSpec(name=spec.name, description=spec.description, cells=tuple(cells), skipped=tuple(skipped),
                     families=tuple(families), source=str(file or ""), readme_template=readme,
                     comparison=comparison)


def _reference(cmp: _Compare, labels: list[str], *, file: str | None, base_dir: Path | None):
    """(rows of the reference table, family mapping, column): what the write-up compares with. A CSV table, or
    a JSON file with a ``rows`` list (e.g. a sweep's sweep.json, whose numbers are not rounded)."""
    import csv
    import json

    path = (base_dir or Path(".")) / cmp.table
    try:
        text = path.read_text(encoding="utf-8")
        rows = json.loads(text)["rows"] if path.suffix == ".json" else list(csv.DictReader(text.splitlines()))
    except OSError as exc:
        raise InputError(f"cannot read the reference table {cmp.table!r} ({exc.strerror})", file=file,
                         key="compare.table") from None
    except (ValueError, KeyError, TypeError):
        raise InputError(f"the reference table {cmp.table!r} is not a CSV table or a JSON file with rows",
                         file=file, key="compare.table") from None
    if rows and not {"family", "n", cmp.column} <= set(rows[0]):
        raise InputError(f"the reference table needs the columns family, n and {cmp.column}", file=file,
                         key="compare.table")
    for ref, fam in cmp.families.items():
        if fam not in labels:
            raise InputError(f"{fam!r} is not a family of this atlas", file=file, key=f"compare.families.{ref}")
    return (tuple(rows), dict(cmp.families), cmp.column)


def load_atlas(path: str | Path):
    """Read and validate an atlas YAML file (paths in it are relative to it)."""
    data = read_yaml_mapping(path, what="atlas")
    return atlas_from_mapping(data, file=str(path), base_dir=Path(path).parent)
