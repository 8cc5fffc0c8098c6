"""The claims decided on the tables of a run: the verdict on the interval value ± q·SE
(``verdict``, ``bounds``) of a quantity read from its table (reading.read) against the
supplemental's value (printed), and the claims table's rows (``decide`` one claim,
``evaluate`` every claim with the causes of those not reproduced, ``tally`` the distinct
decided ones).

Pure Python and scipy: no Mitsuba, Dr.Jit or render folders.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

# the quantile functions themselves (scipy.stats would add a second to every DAG build)
from scipy.special import ndtri, stdtrit

from .. import supplemental
from ..files.tables import missing
from ..measure.replication import welch_satterthwaite
from ..pipeline.plan import Plan
from ..pipeline.settings import Settings
from ..vocabulary import LEARNED_MODES, Row
from .printed import printed_disagrees, printed_note, supplemental_value
from .quantities import in_study
from .reading import Reading, read
from .spec import (AT_STATED_N, DECIDED, FIGURE_TABLES, INCONCLUSIVE, NOT_APPLICABLE, NOT_REPRODUCED, PER_SAMPLE,
                   PER_SAMPLE_KEY, READINGS_DIFFER, REPRODUCED, Claim, ClaimError, ClaimsSpec, Quantity,
                   Tolerances, load, resolve, unit_of)
from .units import format_value, measured

UNEXPLAINED = "unexplained"    # the cause of a not-reproduced row that nothing measured explains
# The mask whose pixels a quantity's key averages over (an empty mask: not applicable)
MASK_OF = {"alpha_unlit": "unlit", "alpha_indirect": "indirect", "alpha_direct": "direct",
           "clamp_distance_direct": "direct"}


# ----------------------------------------------------------------------- the verdict

def quantile(false_alarm_rate: float, df: float) -> float:
    """The one-sided bound, in standard errors, that a correct value passes with probability
    1 − ``false_alarm_rate``: Student's t with ``df`` degrees of freedom (normal for inf)."""
    if df is None or math.isnan(df) or df < 1:
        return math.nan
    p = 1.0 - false_alarm_rate
    return float(stdtrit(df, p)) if math.isfinite(df) else float(ndtri(p))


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


def bounds(claim: Claim, supplemental_: float | None, decision: Tolerances, unit: str = "α"):
    """(kind, low, high, the rule in words) of a claim's verdict (see ``verdict``)."""
    rate = decision.false_alarm_rate
    band = f"at a false-alarm rate of {rate:g} per bound"
    if claim.rule == "size":
        if supplemental_ is None:
            raise ClaimError(f"claim {claim.claim!r}: a size claim needs the supplemental's value")
        f = decision.size_factor
        return "band", supplemental_ / f, supplemental_ * f, f"within ×÷{f:g} of the supplemental's, {band}"
    if claim.rule == "near":
        a = decision.alpha
        return "band", claim.value - a, claim.value + a, f"within {claim.value:g} ± {a:g}, {band}"
    if claim.rule == "at_least":
        r = decision.rounding
        return "at_least", claim.value - r, math.inf, f"at least {claim.value:g} (to {r:g})"
    if claim.rule == "reaches":
        r = decision.reach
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


def _decide(claim: Claim, tables: Mapping, plan: Plan, decision: Tolerances, supplemental_: float | None,
            shown_M: Mapping | None = None) -> Decision:
    left = read(claim.quantity, tables, plan, claim.claim, shown_M)
    right = read(claim.than, tables, plan, claim.claim, shown_M) if isinstance(claim.than, Quantity) else None
    x, se, df = _combine(claim, left, right)
    unit = _row_unit(claim)
    kind, low, high, rule = bounds(claim, supplemental_, decision, unit)
    q = quantile(decision.false_alarm_rate, df)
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


@dataclass
class ClaimRow:
    """One claim decided: the claims table's cells (``cells``, CLAIM_COLUMNS' keys; the
    evaluation adds its id, what it re-reads and its cause), the claim, and the decisions
    of the same claim its cause looks at: at the supplemental's N, and in each study."""

    claim: Claim
    cells: dict
    at_stated_N: Decision | None = None
    studies: dict[str, Decision] = field(default_factory=dict)


def decide(claim: Claim, tables: Mapping[str, list[dict]], plan: Plan, spec: ClaimsSpec,
           studies: Mapping[str, Mapping[str, list[dict]]] | None = None) -> ClaimRow:
    """The claims table's row of one claim of ``plan`` (``studies``: {study: its tables},
    read for the claims of their scenes). Where the supplemental's
    printed ε_rel and its printed V and T disagree, the row is decided against both and,
    where the two verdicts differ, it is READINGS_DIFFER (outside the tally)."""
    decision = spec.decision
    supplemental_ = supplemental_value(claim, spec.printed)
    settings = plan.settings
    d = _decide(claim, tables, plan, decision, supplemental_)
    result, unit = d.verdict, _row_unit(claim)
    notes = _budget_note(claim.quantity, d.left, settings)
    if d.right is not None:
        notes += [n for n in _budget_note(claim.than, d.right, settings) if n.startswith("best")]
    notes += printed_note(claim, spec.printed)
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
    if claim.status is None and printed_disagrees(claim, spec.printed):
        from_VT = supplemental_value(claim, spec.printed, from_VT=True)
        other = _decide(claim, tables, plan, decision, from_VT)
        notes.append(f"against the printed V and T ({format_value(from_VT, unit)}): {other.verdict}; against the "
                     f"printed ε_rel ({format_value(supplemental_, unit)}): {d.verdict}")
        if other.verdict != d.verdict:
            result = READINGS_DIFFER
    if claim.status is not None:
        result = claim.status
        notes.insert(0, claim.why)
    row = ClaimRow(claim, {})
    at_N = _at_stated_N(claim)
    if at_N is not None and claim.status is None:
        n = row.at_stated_N = _decide(at_N, tables, plan, decision, supplemental_)
        notes.append(f"at N = {supplemental.N}, from this run's phases: {measured(n.x, n.se, unit)} ({n.verdict})")
    for name, study in spec.studies.items():
        if studies and in_study(claim, study):
            shown = {s: study.shown_learn_spp for s in study.scenes} if study.shown_learn_spp else None
            sd = row.studies[name] = _decide(claim, studies[name], plan, decision, supplemental_, shown)
            notes.append(f"{study.what} (the committed study {name}, {study.seeds} "
                         f"seed{'s' * (study.seeds != 1)}): "
                         f"{measured(sd.x, sd.se, unit)} ({sd.verdict})")
    row.cells = {"claim": claim.claim, "group": claim.group, "source": claim.source, "kind": _kind(claim),
                 "reading": claim.reading, "supplemental": supplemental_, "reproduced": d.x, "se": d.se,
                 "df": d.df if math.isfinite(d.df) else None, "rule": d.rule,
                 "verdict": result, "direction": d.direction() if result == NOT_REPRODUCED else "",
                 "note": "; ".join(notes), "figure": plan.figures[claim.figure].stem, "unit": unit}
    return row


def _kind(claim: Claim) -> str:
    """What a row decides, for the headline: an ordering or a size (its reading apart)."""
    return "size" if claim.rule == "size" else "ordering"


def _reading_key(claim: Claim) -> tuple:
    """What a row claims of a measurement: its quantities, how they combine, and its rule,
    so that an ordering and a size on the same measurement are two claims."""
    return (claim.quantity, claim.than if isinstance(claim.than, Quantity) else None, claim.rule)


def _cause(row: ClaimRow, rows_by_claim: Mapping[str, dict], spec: ClaimsSpec) -> str:
    """What moves a not-reproduced row: a departure whose measured effect reproduces it (N,
    from the run's phases; a committed study's change), a premise that fails, the clock for
    a timed row whose per-sample twin reproduces, else "unexplained" with what was tried."""
    at_N = row.at_stated_N
    if at_N is not None and at_N.verdict == REPRODUCED:
        return f"N: at the supplemental's N = {supplemental.N} it is reproduced (see the note)"
    for name, sd in row.studies.items():
        if sd.verdict == REPRODUCED:
            return f"{spec.studies[name].what} it is reproduced (the committed study {name}; see the note)"
    claim = row.claim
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
        (spec.studies[name].what, sd.verdict) for name, sd in row.studies.items()]
    return UNEXPLAINED + "".join(f"; {verdict} {what}" for what, verdict in tried)


def evaluate(plan: Plan, tables: Mapping[str, list[dict]], spec: ClaimsSpec | None = None,
             studies: Mapping[str, Mapping[str, list[dict]]] | None = None) -> list[dict]:
    """Every claim's row, decided on ``tables`` ({stem: rows of read_table}), numbered
    (``id``); a row that re-reads an earlier row's measurement names it (``same_as``) and
    is left out of the tally; each not-reproduced row has its ``cause``."""
    spec = spec if spec is not None else load()
    if studies is not None and set(studies) != set(spec.studies):
        raise ClaimError(f"the studies' tables given ({', '.join(sorted(studies)) or 'none'}) are not those of "
                         f"claims.yaml ({', '.join(sorted(spec.studies))})")
    rows, first = [], {}
    for i, c in enumerate(resolve(plan, spec), 1):
        row = decide(c, tables, plan, spec, studies)
        row.cells["id"] = i
        row.cells["same_as"] = first.get(_reading_key(c))
        first.setdefault(_reading_key(c), i)
        rows.append(row)
    by_claim = {r.claim.claim: r.cells for r in rows}
    for row in rows:
        row.cells["cause"] = _cause(row, by_claim, spec) if row.cells["verdict"] == NOT_REPRODUCED else ""
    return [row.cells for row in rows]


def tally(rows: Sequence[dict]) -> dict[str, int]:
    """The decided verdicts of the distinct claims: rows re-reading another's measurement,
    and those not comparable, not applicable or by construction, are left out."""
    counted = [r for r in rows if r["verdict"] in DECIDED and missing(r.get("same_as"))]
    return {v: sum(r["verdict"] == v for r in counted) for v in DECIDED}
