"""A claim's quantity read from a run's tables (``read``): the rows of its render, a best
chosen on the first seed and reported on the others, and its value, standard error and
degrees of freedom (a ``Reading``)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ..measure.replication import welch_satterthwaite
from ..pipeline.names import ALPHA_REF, NEWTON, VARIANCE
from ..pipeline.plan import Plan
from ..vocabulary import LEARNED_MODES, Row
from .quantities import VALIDATION_STEM, table_stem
from .spec import AT_STATED_N, BEST, EXTREMES, PER_SAMPLE_KEY, RAYS_KEY, TIMED_KEY, ClaimError, Quantity, kind_figure


@dataclass(frozen=True)
class Reading:
    """A quantity's value and standard error (None: the table has no error for it) with
    its degrees of freedom (the table's; inf for an error over many pixels), the
    row it came from, the K the quantity asked for, and, for a best, how it was chosen."""

    value: float
    se: float | None
    row: dict
    K: int | None
    df: float = math.inf
    chosen: str = ""


def _number(value) -> float:
    """A table's value as a number; NaN for none, or for a word in its place ("not timed")."""
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else math.nan


def _rows(q: Quantity, tables: Mapping[str, list[dict]], catalogue: Mapping) -> list[dict]:
    """The rows of the quantity's table of each of its scenes."""
    rows = []
    for scene in q.scenes:
        stem = table_stem(catalogue, q.table, scene)
        if stem not in tables:
            raise ClaimError(f"table {stem} is not among the tables given ({', '.join(sorted(tables))})")
        rows += [r for r in tables[stem] if r[Row.SCENE] == scene]
    return rows


def _papers(plan: Plan, name: str) -> bool:
    """Whether a render is of the supplemental's method: Newton on V from α₀ = 0.5."""
    r = plan.render(name)
    return (r.alpha0, r.learner, r.objective) == (ALPHA_REF, NEWTON, VARIANCE)


def _nearest_K(rows: list[dict], K: int) -> list[dict]:
    """Per scene, the rows of the largest K not above ``K`` (the smallest K when all are above)."""
    out = []
    for scene in dict.fromkeys(r[Row.SCENE] for r in rows):
        ks = sorted({r[Row.K] for r in rows if r[Row.SCENE] == scene})
        k = max([k for k in ks if k <= K] or ks[:1])
        out += [r for r in rows if r[Row.SCENE] == scene and r[Row.K] == k]
    return out


def _extreme(rows: list[dict], column: str, which: str) -> list[dict]:
    """Per scene, the rows of the smallest or largest value of a column."""
    pick = EXTREMES[which]
    return [r for r in rows if r[column] == pick(x[column] for x in rows if x[Row.SCENE] == r[Row.SCENE])]


def _select(q: Quantity, rows: list[dict], plan: Plan, shown_M: Mapping[str, int]) -> list[dict]:
    """The rows of a quantity's render (see Quantity)."""
    if q.name is not None:
        return [r for r in rows if r[Row.NAME] == q.name]
    if q.ceiling:
        ceilings = kind_figure(plan.figures, "learners").ceiling
        names = {s: name if q.learner is None else plan.with_learner(name, q.learner) for s, name in ceilings.items()}
        return [r for r in rows if r[Row.NAME] == names[r[Row.SCENE]]]
    if q.table in CEILING_TABLES:   # a ceiling's counts (with any learner) are no M of the compared renders
        ceilings = kind_figure(plan.figures, "learners").ceiling
        rows = [r for r in rows if not _ceilings_counts(plan, r, ceilings)]
    if q.table == "decomposition":   # the film study's renders of each scene
        films = kind_figure(plan.figures, "decomposition").films
        rows = [r for r in rows if r[Row.NAME] in films.get(r[Row.SCENE], ())]
        if q.film is not None:
            rows = _extreme(rows, "film_resolution", q.film)
    rows = [r for r in rows if r.get(Row.STRATEGIES) in q.strategies]
    if q.learner is None and q.objective is None:
        rows = [r for r in rows if _papers(plan, r[Row.NAME])]
    else:
        rows = [r for r in rows if plan.render(r[Row.NAME]).learner == (q.learner or NEWTON)
                and plan.render(r[Row.NAME]).objective == (q.objective or VARIANCE)]
    if q.learning is not None:
        rows = [r for r in rows if r[Row.LEARNING] == q.learning]
    if q.learning in LEARNED_MODES:
        if q.M in EXTREMES:
            rows = _extreme(rows, "learn_spp", q.M)
        elif q.M is not None:
            rows = [r for r in rows if r[Row.M] == q.M]
        elif q.best is None:
            rows = [r for r in rows if r[Row.M] == shown_M[r[Row.SCENE]]]
    if q.K is not None and rows:
        rows = _nearest_K(rows, q.K)
    return rows


# The tables that have the converged ceilings' rows beside the renders they are compared with.
CEILING_TABLES = ("learners", "control_variate")


def _ceilings_counts(plan: Plan, row: dict, ceilings: Mapping[str, str]) -> bool:
    """Whether a row's render has its scene's converged ceiling's M and K (any learner)."""
    if row[Row.REFERENCE]:
        return False
    r, top = plan.render(row[Row.NAME]), plan.render(ceilings[row[Row.SCENE]])
    return (r.strategies, r.learning, r.M, r.K) == (top.strategies, top.learning, top.M, top.K)


def _held_out(q: Quantity, rows: list[dict], per_seed: Sequence[dict]) -> Reading:
    """A best without the winner's curse: the row chosen on the first seed alone (its
    per-seed value, from the validation table), its value reported on the other seeds
    (the summary's held-out mean, with its pixel-wise standard error and degrees of
    freedom). A timed ε_rel is that over the row's time ratio, Welch–Satterthwaite's
    degrees of freedom."""
    timed = q.key == TIMED_KEY
    base = PER_SAMPLE_KEY if timed else q.key
    if base not in (PER_SAMPLE_KEY, AT_STATED_N, RAYS_KEY):
        raise ClaimError(f"a best reads ε_rel (timed, per sample, by rays or at the supplemental's N), not {q.key!r}")
    seeds: dict[tuple, dict[int, float]] = {}
    for r in per_seed:
        seeds.setdefault((r[Row.SCENE], r[Row.NAME]), {})[int(r[Row.SEED])] = _number(r[base])
    most = max(len(seeds.get((r[Row.SCENE], r[Row.NAME]), {})) for r in rows)
    rows = [r for r in rows if len(seeds.get((r[Row.SCENE], r[Row.NAME]), {})) == most
            and (not timed or not math.isnan(_number(r[Row.TIME_RATIO])))]
    if not rows:
        return Reading(math.nan, math.nan, {}, q.K)

    def ratio(r):
        return _number(r[Row.TIME_RATIO]) if timed else 1.0

    first = min(seeds[rows[0]["scene"], rows[0]["name"]])
    row = BEST[q.best](rows, key=lambda r: seeds[r[Row.SCENE], r[Row.NAME]][first] / ratio(r))
    rest = len(seeds[row[Row.SCENE], row[Row.NAME]]) - 1
    chosen = f"chosen on seed {first}, reported on {rest} other seed{'s' * (rest != 1)}"
    if not rest:
        return Reading(math.nan, math.nan, row, q.K, chosen=chosen + ": none left")
    held = base + Row.HELD_OUT
    mean, se, df = _number(row[held]), _number(row[held + Row.SE]), _number(row[held + Row.DF])
    if timed:
        t, t_se, t_df = ratio(row), _number(row[Row.TIME_RATIO + Row.SE]), _number(row[Row.TIME_RATIO + Row.DF])
        errors = (se / mean, t_se / t)
        mean, se, df = mean / t, mean / t * math.hypot(*errors), welch_satterthwaite(errors, (df, t_df))
    return Reading(mean, se, row, q.K, df=df, chosen=chosen)


def read(q: Quantity, tables: Mapping[str, list[dict]], plan: Plan, claim: str = "",
         shown_M: Mapping[str, int] | None = None) -> Reading:
    """Read a quantity from the tables ({stem: rows of read_table}, a best also the
    validation table's per-seed rows), of the renders of ``plan``: ClaimError when its
    rows or its key are missing, or when it names more than one row without ``best``.
    ``shown_M``: per scene the M that an unnamed learned render has (the budget's shown M
    by default)."""
    budget = plan.budget
    shown_M = shown_M or {s: budget.shown_M(s) for s in plan.settings.scenes}
    rows = _select(q, _rows(q, tables, plan.figures), plan, shown_M)
    if not rows:
        raise ClaimError(f"claim {claim!r}: no row of {q.table} ({', '.join(q.scenes)}) matches {q}")
    if any(q.key not in r for r in rows):
        raise ClaimError(f"claim {claim!r}: the {q.table} table has no column {q.key!r}")
    se_key = f"{q.key}_se"
    if q.best is not None and q.table != "quantities":
        if VALIDATION_STEM not in tables:
            raise ClaimError(f"claim {claim!r}: a best needs the {VALIDATION_STEM} table's per-seed rows")
        return _held_out(q, rows, tables[VALIDATION_STEM])
    if q.best is not None:   # an exact quantity (no error): the best of every row
        row = BEST[q.best](rows, key=lambda r: _number(r[q.key]))
        return Reading(_number(row[q.key]), None, row, q.K)
    if len(rows) != 1:
        raise ClaimError(f"claim {claim!r}: {len(rows)} rows match {q} "
                         f"({', '.join(r[Row.NAME] for r in rows)}); name one, or take the best")
    row = rows[0]
    df_key = q.key + Row.DF
    df = _number(row[df_key]) if df_key in row else math.inf   # an error over many pixels (quantities)
    return Reading(_number(row[q.key]), _number(row[se_key]) if se_key in row else None, row, q.K, df)
