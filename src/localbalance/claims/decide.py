"""The claims decided on the tables of a run: a quantity read from its table (``read``),
the supplemental's value of a row (from the numbers it prints, or the claims file's),
the verdict on the interval value ± q·SE (``verdict``, ``bounds``), and the claims
table's rows (``decide`` one claim, ``evaluate`` every claim with the causes of those not
reproduced, ``tally`` the distinct decided ones).

Pure Python and scipy: no Mitsuba, Dr.Jit or render folders.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

from scipy.stats import norm
from scipy.stats import t as student_t

from .. import supplemental
from ..files.tables import missing
from ..measure.replication import welch_satterthwaite
from ..pipeline.names import ALPHA_REF, NEWTON, VARIANCE, parse, with_learner
from ..pipeline.plan import Plan
from ..pipeline.settings import Settings
from ..vocabulary import LEARNED_MODES, Row
from .quantities import VALIDATION_STEM, in_study, table_stem
from .spec import (AT_STATED_N, BEST, DECIDED, EXTREMES, FIGURE_TABLES, INCONCLUSIVE, NOT_APPLICABLE,
                   NOT_REPRODUCED, PER_SAMPLE, PER_SAMPLE_KEY, RAYS_KEY, READINGS_DIFFER, REPRODUCED, TIMED_KEY,
                   Claim, ClaimError, Quantity, kind_figure, load, printed_block, resolve, unit_of)
from .units import format_value, measured

UNEXPLAINED = "unexplained"    # the cause of a not-reproduced row that nothing measured explains
# The mask whose pixels a quantity's key averages over (an empty mask: not applicable)
MASK_OF = {"alpha_unlit": "unlit", "alpha_indirect": "indirect", "alpha_direct": "direct",
           "clamp_distance_direct": "direct"}


# ----------------------------------------------------------------------- reading a quantity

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


def _rows(q: Quantity, tables: Mapping[str, list[dict]], cat: Mapping, settings: Settings) -> list[dict]:
    rows = []
    for scene in q.scenes:
        stem = table_stem(cat, settings, q.table, scene)
        if stem not in tables:
            raise ClaimError(f"table {stem} is not among the tables given ({', '.join(sorted(tables))})")
        rows += [r for r in tables[stem] if r[Row.SCENE] == scene]
    return rows


def _papers(name: str) -> bool:
    """Whether a render is of the supplemental's method: Newton on V from α₀ = 0.5."""
    r = parse(name)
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


def _select(q: Quantity, rows: list[dict], cat: Mapping, settings: Settings, shown_M: Mapping[str, int]) -> list[dict]:
    """The rows of a quantity's render (see Quantity)."""
    if q.name is not None:
        return [r for r in rows if r[Row.NAME] == q.name]
    if q.ceiling:
        ceilings = kind_figure(cat, "learners").ceiling
        names = {s: name if q.learner is None else with_learner(name, q.learner) for s, name in ceilings.items()}
        return [r for r in rows if r[Row.NAME] == names[r[Row.SCENE]]]
    if q.table in CEILING_TABLES:   # a ceiling's counts (with any learner) are no M of the compared renders
        ceilings = kind_figure(cat, "learners").ceiling
        rows = [r for r in rows if not _ceilings_counts(r, ceilings)]
    if q.table == "decomposition":   # the film study's renders of each scene
        films = kind_figure(cat, "decomposition").films
        rows = [r for r in rows if r[Row.NAME] in films.get(r[Row.SCENE], ())]
        if q.film is not None:
            rows = _extreme(rows, "film_resolution", q.film)
    rows = [r for r in rows if r.get(Row.STRATEGIES) in q.strategies]
    if q.learner is None and q.objective is None:
        rows = [r for r in rows if _papers(r[Row.NAME])]
    else:
        rows = [r for r in rows if parse(r[Row.NAME]).learner == (q.learner or NEWTON)
                and parse(r[Row.NAME]).objective == (q.objective or VARIANCE)]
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


def _ceilings_counts(row: dict, ceilings: Mapping[str, str]) -> bool:
    """Whether a row's render has its scene's converged ceiling's M and K (any learner)."""
    if row[Row.REFERENCE]:
        return False
    r, top = parse(row[Row.NAME]), parse(ceilings[row[Row.SCENE]])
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


def read(q: Quantity, tables: Mapping[str, list[dict]], settings: Settings, cat: Mapping, claim: str = "",
         shown_M: Mapping[str, int] | None = None) -> Reading:
    """Read a quantity from the tables ({stem: rows of read_table}, a best also the
    validation table's per-seed rows): ClaimError when its rows or its key are missing, or
    when it names more than one row without ``best``. ``shown_M``: per scene the M that
    an unnamed learned render has (the budget's shown M by default); ``cat``: the plan's
    figures."""
    shown_M = shown_M or {s: settings.budget.shown_M(s) for s in settings.scenes}
    rows = _select(q, _rows(q, tables, cat, settings), cat, settings, shown_M)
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


# ----------------------------------------------------------------------- the supplemental's values

def _printed_value(key: str, entry: dict, printed_ref: dict, from_VT: bool = False) -> float | None:
    """A printed column's value of a key: ε_rel as printed (timed, and by rays: the
    supplemental's cost is its clock); per sample ε_rel·T/T_ref (its 3–4 printed digits,
    where V_ref/V has 2); V as printed. ``from_VT``: ε_rel read from the printed V and T
    instead, V_ref·T_ref/(V·T), and per sample V_ref/V."""
    if entry is printed_ref and key in (TIMED_KEY, RAYS_KEY, PER_SAMPLE_KEY, AT_STATED_N):
        return 1.0
    if key in (TIMED_KEY, RAYS_KEY):
        if from_VT:
            return printed_ref["V"] * printed_ref["T"] / (entry["V"] * entry["T"])
        return entry["epsilon_rel"] / 100.0
    if key in (PER_SAMPLE_KEY, AT_STATED_N):
        if from_VT:
            return printed_ref["V"] / entry["V"]
        return entry["epsilon_rel"] / 100.0 * entry["T"] / printed_ref["T"]
    if key == "V":
        return entry["V"]
    return None


def printed_disagreement(entry: dict, printed_ref: dict) -> float | None:
    """ε_rel = V_ref·T_ref / (V·T) of a printed column's V and T where it disagrees with
    the printed ε_rel beyond the rounding of the printed digits (V to 0.01, T to 1 s),
    else None."""
    from_VT = printed_ref["V"] * printed_ref["T"] / (entry["V"] * entry["T"])
    rounding = 0.005 / entry["V"] + 0.005 / printed_ref["V"] + 0.5 / entry["T"] + 0.5 / printed_ref["T"]
    return from_VT if abs(from_VT / (entry["epsilon_rel"] / 100.0) - 1.0) > rounding else None


def _printed_entries(q: Quantity, printed: Mapping) -> list[tuple[dict, dict]] | None:
    """(column, reference) of every printed column a quantity reads; None where none is printed."""
    if q.table not in FIGURE_TABLES:
        return None
    block = printed_block(q.table, printed)
    out = []
    for scene in q.scenes:
        if scene not in block:
            return None
        figure = block[scene]
        if q.learning == "none":
            out.append((figure["reference"], figure["reference"]))
        elif q.learning in figure:
            columns = figure[q.learning]
            out += [(columns[q.K], figure["reference"])] if q.K is not None else [
                (c, figure["reference"]) for c in columns.values()]
        else:
            return None
    return out


def paper_value(q: Quantity, printed: Mapping, from_VT: bool = False) -> float | None:
    """The supplemental's value of a quantity from the numbers Figs. 6–10 print (a curves
    table reads those of the scene's renders figure; ``from_VT``: ε_rel from the printed
    V and T); None where it prints none."""
    entries = _printed_entries(q, printed)
    if not entries:
        return None
    values = [_printed_value(q.key, e, ref, from_VT) for e, ref in entries]
    if None in values:
        return None
    if q.best is None and len(values) != 1:
        raise ClaimError(f"{q}: the supplemental prints {len(values)} values; take the best")
    return BEST[q.best](values) if q.best else values[0]


def supplemental_value(claim: Claim, printed: Mapping, from_VT: bool = False) -> float | None:
    """The supplemental's value of the row: of its quantity, or of the difference (the
    ratio, for ``reaches``) of its two (``from_VT``: read from the printed V and T)."""
    left = claim.supplemental if claim.supplemental is not None else paper_value(claim.quantity, printed, from_VT)
    if isinstance(claim.than, Quantity):
        right = paper_value(claim.than, printed, from_VT)
        return None if left is None or right is None else left - right
    return left


def _printed_disagrees(claim: Claim, printed: Mapping) -> bool:
    """Whether a printed column the row reads has a V and T that disagree with its
    printed ε_rel beyond rounding (then the row is decided against both readings)."""
    return claim.supplemental is None and any(
        entry is not reference and printed_disagreement(entry, reference) is not None
        for q in (claim.quantity, claim.than) if isinstance(q, Quantity) and not q.best
        and q.key in (TIMED_KEY, PER_SAMPLE_KEY, RAYS_KEY, AT_STATED_N)
        for entry, reference in _printed_entries(q, printed) or ())


def _printed_note(claim: Claim, printed: Mapping) -> list[str]:
    """Where the printed V and T of a column the row reads disagree with its printed ε_rel."""
    notes = []
    for q in (claim.quantity, claim.than):
        if not isinstance(q, Quantity) or q.best or q.key not in (TIMED_KEY, PER_SAMPLE_KEY, RAYS_KEY):
            continue
        for entry, reference in _printed_entries(q, printed) or ():
            if entry is not reference and (from_VT := printed_disagreement(entry, reference)) is not None:
                notes.append(f"the supplemental's V and T give ε_rel {100 * from_VT:.1f} %, its printed "
                             f"ε_rel {entry['epsilon_rel']:g} % (beyond rounding; the per-sample value "
                             f"follows ε_rel·T/T_ref)")
    return notes


# ----------------------------------------------------------------------- the verdict

def quantile(false_alarm_rate: float, df: float) -> float:
    """The one-sided bound, in standard errors, that a correct value passes with probability
    1 − ``false_alarm_rate``: Student's t with ``df`` degrees of freedom (normal for inf)."""
    if df is None or math.isnan(df) or df < 1:
        return math.nan
    return float(student_t.ppf(1.0 - false_alarm_rate, df)) if math.isfinite(df) else float(
        norm.ppf(1.0 - false_alarm_rate))


def verdict(kind: str, x: float, se: float | None, z: float, low: float = -math.inf,
            high: float = math.inf) -> str:
    """Decide x ± z·se: ``band`` (inside [low, high]), ``above`` low, ``below`` high, or
    ``at_least`` low (no standard error: x is exact). Inconclusive when the interval
    straddles a bound, or without a value or a standard error."""
    if math.isnan(x):
        return INCONCLUSIVE
    if kind == "at_least":
        return REPRODUCED if x >= low else NOT_REPRODUCED
    if se is None or math.isnan(se) or math.isnan(z):
        return INCONCLUSIVE
    a, b = x - z * se, x + z * se
    if kind == "band":
        if low <= a and b <= high:
            return REPRODUCED
        return NOT_REPRODUCED if b < low or a > high else INCONCLUSIVE
    if kind == "above":
        return REPRODUCED if a > low else NOT_REPRODUCED if b <= low else INCONCLUSIVE
    if kind == "below":
        return REPRODUCED if b < high else NOT_REPRODUCED if a >= high else INCONCLUSIVE
    raise ValueError(f"verdict: kind {kind!r}; allowed: band, above, below, at_least")


def stated_M(scene: str) -> int:
    """The supplemental's M of a scene's figures (the bathroom's is its own)."""
    known = supplemental.facts()["stated"]
    return supplemental.stated(f"M_{scene}" if f"M_{scene}" in known else "M")


def _budget_note(q: Quantity, reading: Reading, settings: Settings) -> list[str]:
    """Where the budget renders a quantity's row otherwise than the supplemental states."""
    budget = settings.budget
    row, notes = reading.row, []
    learned = row.get(Row.LEARNING) in LEARNED_MODES
    on_renders = q.table in FIGURE_TABLES and bool(row)
    pairs = [("N", budget.spp, supplemental.N)] if on_renders else []
    if on_renders and learned and q.best is None:
        pairs.append(("M", row[Row.M], stated_M(row[Row.SCENE])))
    if reading.K is not None and row.get(Row.K) is not None and on_renders:
        pairs.append(("K", row[Row.K], reading.K))
    notes += [f"{name} = {b} (supplemental: {p})" for name, b, p in pairs if b != p]
    if q.table == "learners" and learned:
        notes.append(f"render {row[Row.NAME]}")
    if q.best is not None and learned:
        notes.append(f"best: {row[Row.SCENE]} M = {row[Row.M]}, K = {row[Row.K]}"
                     + (f", {reading.chosen}" if reading.chosen else ""))
    return notes


def bounds(claim: Claim, supplemental_: float | None, decision: dict, unit: str = "α"):
    """(kind, low, high, the rule in words) of a claim's verdict (see ``verdict``)."""
    rate = decision["false_alarm_rate"]
    band = f"at a false-alarm rate of {rate:g} per bound"
    if claim.rule == "size":
        if supplemental_ is None:
            raise ClaimError(f"claim {claim.claim!r}: a size claim needs the supplemental's value")
        f = decision["size_factor"]
        return "band", supplemental_ / f, supplemental_ * f, f"within ×÷{f:g} of the supplemental's, {band}"
    if claim.rule == "near":
        a = decision["alpha"]
        return "band", claim.value - a, claim.value + a, f"within {claim.value:g} ± {a:g}, {band}"
    if claim.rule == "at_least":
        r = decision["rounding"]
        return "at_least", claim.value - r, math.inf, f"at least {claim.value:g} (to {r:g})"
    if claim.rule == "reaches":
        r = decision["reach"]
        return "above", r, r, f"the ratio above {r:g}, {band}"
    difference = isinstance(claim.than, Quantity)
    bound = 0.0 if difference else float(claim.than)
    what = "the difference" if difference else "the value"
    return claim.rule, bound, bound, f"{what} {claim.rule} {format_value(bound, unit)}, {band}"


def _combine(claim: Claim, left: Reading, right: Reading | None) -> tuple[float, float | None, float]:
    """(x, se, df) of a row: its quantity, or the difference (``reaches``: the ratio) of
    its two, with Welch–Satterthwaite's degrees of freedom (the two taken independent)."""
    if right is None:
        return left.value, left.se, left.df
    if left.se is None or right.se is None:
        x = left.value / right.value if claim.rule == "reaches" else left.value - right.value
        return x, None, min(left.df, right.df)
    dfs = (left.df, right.df)
    if claim.rule == "reaches":
        x = left.value / right.value
        errors = (left.se / left.value, right.se / right.value)
        return x, x * math.hypot(*errors), welch_satterthwaite(errors, dfs)
    errors = (left.se, right.se)
    return left.value - right.value, math.hypot(*errors), welch_satterthwaite(errors, dfs)


@dataclass(frozen=True)
class Decision:
    """A row's value, its error, degrees of freedom and verdict, with the bounds it was
    decided against (``bounds``) and the quantile q of its interval x ± q·SE."""

    x: float
    se: float | None
    df: float
    verdict: str
    rule: str            # the rule in words (bounds)
    left: Reading
    right: Reading | None
    kind: str = "band"
    low: float = -math.inf
    high: float = math.inf
    q: float = math.nan

    def direction(self) -> str:
        """Where a value that is not reproduced lies: "above" or "below" the claim's band
        or bound; "" for any other verdict."""
        if self.verdict != NOT_REPRODUCED:
            return ""
        if self.kind in ("above", "at_least"):
            return "below"
        if self.kind == "below":
            return "above"
        return "above" if self.x > self.high else "below"

    def straddled(self, unit: str) -> str:
        """For an inconclusive row with an error: the bounds its interval x ± q·SE holds,
        in words (that the value lies within q·SE of them)."""
        if self.verdict != INCONCLUSIVE or missing(self.se) or math.isnan(self.x) or math.isnan(self.q):
            return ""
        a, b = self.x - self.q * self.se, self.x + self.q * self.se
        held = [bound for bound in dict.fromkeys((self.low, self.high)) if math.isfinite(bound) and a < bound <= b]
        if not held:
            return ""
        return (f"within q·SE = {format_value(self.q * self.se, unit)} (q = {self.q:.2f}) of the bound "
                + " and ".join(format_value(bound, unit) for bound in held))


def _decide(claim: Claim, tables: Mapping, settings: Settings, decision: dict, supplemental_: float | None,
            cat: Mapping, shown_M: Mapping | None = None) -> Decision:
    left = read(claim.quantity, tables, settings, cat, claim.claim, shown_M)
    right = read(claim.than, tables, settings, cat, claim.claim, shown_M) if isinstance(claim.than, Quantity) else None
    x, se, df = _combine(claim, left, right)
    unit = _row_unit(claim)
    kind, low, high, rule = bounds(claim, supplemental_, decision, unit)
    q = quantile(decision["false_alarm_rate"], df)
    return Decision(x, se, df, verdict(kind, x, se, q, low, high), rule, left, right, kind, low, high, q)


def _row_unit(claim: Claim) -> str:
    unit = unit_of(claim.quantity.key)
    if claim.rule == "reaches":
        return "×"
    return "pp" if isinstance(claim.than, Quantity) and unit == "%" else unit


def _at_stated_N(claim: Claim) -> Claim | None:
    """The row's claim read at the supplemental's N from the run's phases (per-sample ε_rel
    rows of the figure tables), or None."""
    if claim.quantity.key != PER_SAMPLE_KEY or claim.quantity.table not in FIGURE_TABLES + ("learners",):
        return None
    return replace(claim, quantity=replace(claim.quantity, key=AT_STATED_N),
                   than=replace(claim.than, key=AT_STATED_N) if isinstance(claim.than, Quantity) else claim.than)


def decide(claim: Claim, tables: Mapping[str, list[dict]], settings: Settings, spec: dict, cat: Mapping,
           studies: Mapping[str, Mapping[str, list[dict]]] | None = None) -> dict:
    """The claims table's row of one claim (``cat``: the plan's figures; ``studies``:
    {study: its tables}, read for the claims of their scenes). Where the supplemental's
    printed ε_rel and its printed V and T disagree, the row is decided against both and,
    where the two verdicts differ, it is READINGS_DIFFER (outside the tally)."""
    decision = spec["decision"]
    supplemental_ = supplemental_value(claim, spec["printed"])
    d = _decide(claim, tables, settings, decision, supplemental_, cat)
    result, unit = d.verdict, _row_unit(claim)
    notes = _budget_note(claim.quantity, d.left, settings)
    if d.right is not None:
        notes += [n for n in _budget_note(claim.than, d.right, settings) if n.startswith("best")]
    notes += _printed_note(claim, spec["printed"])
    words = [r.row[q.key] for r, q in ((d.left, claim.quantity), (d.right, claim.than))
             if r is not None and isinstance(r.row.get(q.key), str)]
    mask = MASK_OF.get(claim.quantity.key)
    if words:
        notes.append(f"no value: {', '.join(dict.fromkeys(words))}")
    elif math.isnan(d.x) and mask is not None:
        result = NOT_APPLICABLE
        notes.append(f"no pixel of the scene is {mask} (an empty mask)")
    elif math.isnan(d.x):
        notes.append("no value (not measured)")
    elif result == INCONCLUSIVE and missing(d.se) and claim.rule != "at_least":
        notes.append("no standard error (a single seed)")
    elif d.straddled(unit):
        notes.append(d.straddled(unit))
    if claim.status is None and _printed_disagrees(claim, spec["printed"]):
        from_VT = supplemental_value(claim, spec["printed"], from_VT=True)
        other = _decide(claim, tables, settings, decision, from_VT, cat)
        notes.append(f"against the printed V and T ({format_value(from_VT, unit)}): {other.verdict}; against the "
                     f"printed ε_rel ({format_value(supplemental_, unit)}): {d.verdict}")
        if other.verdict != d.verdict:
            result = READINGS_DIFFER
    if claim.status is not None:
        result = claim.status
        notes.insert(0, claim.why)
    extra = {}
    at_N = _at_stated_N(claim)
    if at_N is not None and claim.status is None:
        n = _decide(at_N, tables, settings, decision, supplemental_, cat)
        extra["at_stated_N"] = n
        notes.append(f"at N = {supplemental.N}, from this run's phases: {measured(n.x, n.se, unit)} ({n.verdict})")
    for name, study in spec["studies"].items():
        if studies and in_study(claim, study):
            shown = {s: study["shown_learn_spp"] for s in study["scenes"]} if study["shown_learn_spp"] else None
            sd = _decide(claim, studies[name], settings, decision, supplemental_, cat, shown)
            extra.setdefault("studies", {})[name] = sd
            notes.append(f"{study['what']} (the committed study {name}, {study['seeds']} "
                         f"seed{'s' * (study['seeds'] != 1)}): "
                         f"{measured(sd.x, sd.se, unit)} ({sd.verdict})")
    return {"claim": claim.claim, "group": claim.group, "source": claim.source, "kind": _kind(claim),
            "reading": claim.reading, "supplemental": supplemental_, "reproduced": d.x, "se": d.se,
            "df": d.df if math.isfinite(d.df) else None, "rule": d.rule,
            "verdict": result, "direction": d.direction() if result == NOT_REPRODUCED else "",
            "note": "; ".join(notes), "figure": cat[claim.figure].stem, "unit": unit,
            "_claim": claim, "_extra": extra}


def _kind(claim: Claim) -> str:
    """What a row decides, for the headline: an ordering or a size (its reading apart)."""
    return "size" if claim.rule == "size" else "ordering"


def _reading_key(claim: Claim) -> tuple:
    """What a row claims of a measurement: its quantities, how they combine, and its rule,
    so that an ordering and a size on the same measurement are two claims."""
    return (claim.quantity, claim.than if isinstance(claim.than, Quantity) else None, claim.rule)


def _cause(row: dict, rows_by_claim: Mapping[str, dict], spec: dict) -> str:
    """What moves a not-reproduced row: a departure whose measured effect reproduces it (N,
    from the run's phases; a committed study's change), a premise that fails, the clock for
    a timed row whose per-sample twin reproduces, else "unexplained" with what was tried."""
    extra = row["_extra"]
    at_N = extra.get("at_stated_N")
    if at_N is not None and at_N.verdict == REPRODUCED:
        return f"N: at the supplemental's N = {supplemental.N} it is reproduced (see the note)"
    for name, sd in extra.get("studies", {}).items():
        if sd.verdict == REPRODUCED:
            return f"{spec['studies'][name]['what']} it is reproduced (the committed study {name}; see the note)"
    claim = row["_claim"]
    premise = rows_by_claim.get(claim.premise) if claim.premise else None
    if claim.premise and premise is None:
        raise ClaimError(f"claim {claim.claim!r}: its premise {claim.premise!r} is no row of the table")
    if premise is not None and premise["verdict"] == NOT_REPRODUCED:
        return f"its premise is not reproduced in the rebuilt scene: #{premise['id']}, {premise['claim']}"
    if claim.reading != PER_SAMPLE:
        twin = rows_by_claim.get(claim.claim.removesuffix(f", {claim.reading}") + f", {PER_SAMPLE}")
        cost = ("the clock: the time ratios are this run's machine's, not the supplemental's GPUs"
                if claim.version == "timed" else "the cost in rays, where the supplemental's is its GPUs' time")
        if twin is not None and twin["verdict"] == REPRODUCED:
            return f"{cost}; per sample it reproduces (#{twin['id']})"
        if twin is not None and twin["verdict"] == NOT_REPRODUCED:
            return f"as per sample (#{twin['id']}, {twin['direction']}): the samples' variance, before any cost"
    tried = ([(f"at N = {supplemental.N}", at_N.verdict)] if at_N is not None else []) + [
        (spec["studies"][name]["what"], sd.verdict) for name, sd in extra.get("studies", {}).items()]
    return UNEXPLAINED + "".join(f"; {verdict} {what}" for what, verdict in tried)


def evaluate(plan: Plan, tables: Mapping[str, list[dict]], spec: dict | None = None,
             studies: Mapping[str, Mapping[str, list[dict]]] | None = None) -> list[dict]:
    """Every claim's row, decided on ``tables`` ({stem: rows of read_table}), numbered
    (``id``); a row that re-reads an earlier row's measurement names it (``same_as``) and
    is left out of the tally; each not-reproduced row has its ``cause``."""
    spec = spec if spec is not None else load()
    if studies is not None and set(studies) != set(spec["studies"]):
        raise ClaimError(f"the studies' tables given ({', '.join(sorted(studies)) or 'none'}) are not those of "
                         f"claims.yaml ({', '.join(sorted(spec['studies']))})")
    rows, first = [], {}
    for i, c in enumerate(resolve(plan, spec), 1):
        row = decide(c, tables, plan.settings, spec, plan.figures, studies)
        row["id"] = i
        row["same_as"] = first.get(_reading_key(c))
        first.setdefault(_reading_key(c), i)
        rows.append(row)
    by_claim = {r["claim"]: r for r in rows}
    for row in rows:
        row["cause"] = _cause(row, by_claim, spec) if row["verdict"] == NOT_REPRODUCED else ""
    for row in rows:
        del row["_claim"], row["_extra"]
    return rows


def tally(rows: Sequence[dict]) -> dict[str, int]:
    """The decided verdicts of the distinct claims: rows re-reading another's measurement,
    and those not comparable, not applicable or by construction, are left out."""
    counted = [r for r in rows if r["verdict"] in DECIDED and missing(r.get("same_as"))]
    return {v: sum(r["verdict"] == v for r in counted) for v in DECIDED}
