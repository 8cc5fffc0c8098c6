"""The tables the claims write: the claims table (``CLAIM_COLUMNS``, its caption and the
report's front page in reStructuredText; ``write_claims`` decides and writes it) and the
columns and caption of the claims' own quantities table; both through the one table
writer, localbalance.files.tables."""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence

from .. import supplemental
from ..files.atomic import write_text
from ..files.tables import Column, missing, read_table, write_table
from ..pipeline.plan import Plan
from ..pipeline.settings import Settings
from .decide import evaluate, tally
from .quantities import MASKS
from .spec import REPRODUCED, ClaimsSpec, load
from .units import format_value, measured

CLAIMS_STEM = "claims"    # figures/{budget}/claims.{csv,md,tex,rst}


class _Cell(Column):
    """A column whose value a row may lack (a claim the supplemental gives no number for, a
    quantity a row has not): an empty CSV cell, "–" in Markdown and LaTeX."""

    def value(self, row: dict) -> object:
        return row.get(self.key)

    def values(self, row: dict) -> list[object]:
        return [row.get(k) for k in self.keys()]

    def cell(self, row: dict) -> str:
        value = row.get(self.key)
        if missing(value) or value == "":   # an empty cause: nothing to say
            return "–"
        se = row.get(f"{self.key}_se") if self.se else None
        return self.fmt(value) if missing(se) else f"{self.fmt(value)} ± {self.fmt(se)}"


class _Value(_Cell):
    """A number in the row's unit (CSV: exact)."""

    def cell(self, row: dict) -> str:
        return format_value(row.get(self.key), row["unit"], sign=row["unit"] == "pp")


class _Measured(_Cell):
    """``reproduced`` ± ``se`` in the row's unit (CSV: the two and the unit)."""

    def keys(self) -> list[str]:
        return ["reproduced", "se", "unit"]

    def cell(self, row: dict) -> str:
        return measured(row["reproduced"], row.get("se"), row["unit"])


class _Link(_Cell):
    """The id of the row whose measurement this one re-reads, as "#n"."""

    def cell(self, row: dict) -> str:
        return "–" if missing(row.get(self.key)) else f"#{int(row[self.key])}"


class _Verdict(_Cell):
    """The verdict, with the direction of a value that is not reproduced (CSV: apart)."""

    def keys(self) -> list[str]:
        return ["verdict", "direction"]

    def cell(self, row: dict) -> str:
        v = row["verdict"]
        direction = row.get("direction")
        text = v if missing(direction) or not direction else f"{v} ({direction})"
        return text if v == REPRODUCED else f"**{text}**"


def _df(value: object) -> str:
    """Degrees of freedom, to 2 significant digits ("∞": an error over many pixels)."""
    return "∞" if missing(value) else f"{float(value):.2g}" if float(value) < 10 else f"{float(value):.0f}"


CLAIM_COLUMNS = (
    _Cell("id", "#"),
    _Cell("claim", "claim"),
    _Cell("group", "group"),
    _Cell("kind", "kind"),
    _Cell("reading", "reading"),
    _Cell("source", "source"),
    _Value("supplemental", "supplemental"),
    _Measured("reproduced", "ours"),
    _Cell("df", "df", _df),
    _Verdict("verdict", "verdict"),
    _Cell("rule", "rule"),
    _Link("same_as", "re-reads"),
    _Cell("cause", "cause"),
    _Cell("note", "note"),
    _Cell("figure", "figure"),
)
# The columns at a glance (the report's page, docs/results.md); the rest is folded per row
GLANCE = ("id", "claim", "supplemental", "reproduced", "df", "verdict")
FOLDED = ("source", "rule", "same_as", "cause", "note")


def _in(unit: str):
    return lambda value: format_value(value, unit)


# The claims' own quantities table (quantities.quantity_rows): per scene its ground truths'
# row, per render the weights over the masks
QUANTITY_COLUMNS = (
    _Cell("scene", "scene"),
    _Cell("name", "render"),
    _Cell("strategies", "strategies"),
    _Cell("learning", "learning"),
    _Cell("learn_spp", "M"),
    _Cell("iterations", "K"),
    _Cell("seeds", "seeds"),
    _Cell("direct_light_share", "direct share of the light", _in("%"), se=True),
    _Cell("direct_pixel_share", "share of the pixels lit mainly directly", _in("%"), se=True),
    *(_Cell(f"pixels_{m}", f"pixels {m}") for m in ("lit", *MASKS)),
    *(_Cell(f"alpha_{m}", f"α, {m}", _in("α"), se=True) for m in MASKS),
    _Cell("clamp_distance_direct", "α's distance to the clamp, direct", _in("α"), se=True),
    _Cell("alpha0_spread", "spread of α over α₀", _in("α"), se=True),
    _Cell("weight_min", "smallest weight", lambda v: "–" if missing(v) else f"{v:.4f}"),
)

QUANTITY_CAPTION = (
    "The claims' quantities that no figure table has. Per scene (render groundtruth): the "
    "direct ground truth's share of the global one's light over the lit pixels of a Table 1 "
    "surface (± first-order error from both), the share of those pixels lit mainly directly "
    "(± binomial error), and the pixels of each mask: unlit (no direct light, D = 0), indirect "
    "(0 < D ≤ G/2), direct (D > G/2). Per render at its largest K: its smallest weight over every seed and "
    "iteration; for the α maps, the mean BRDF weight α over each mask (each pixel's mean over "
    "the seeds; ± the standard error over the mask's pixels) and its distance to the clamp "
    "over the directly lit pixels; for the convergence, the mean over the lit pixels of the "
    "range of α over the starting α₀.")


def rule_statement(spec: ClaimsSpec) -> str:
    """How a row is decided, in two sentences (the claims table's caption and the results page)."""
    d = spec.decision
    return (f"Each row is decided on its interval value ± q·SE, q the one-sided quantile of Student's t "
            f"at a false-alarm rate of {d.false_alarm_rate:g} per bound with the SE's degrees of freedom "
            f"(df: the SE over the seeds is read pixel by pixel, each pixel's spread between the seeds, "
            f"with Satterthwaite's effective degrees of freedom; a clock's over the seeds, the seeds less "
            f"one; a time ratio's its rounds less one; a combined error Welch–Satterthwaite's; normal, ∞, "
            f"for an error over a mask's pixels), so that a true claim is "
            f"called not reproduced, or a false one reproduced, at most at that rate per bound: an ordering "
            f"holds when the interval lies past its bound, a size when it lies within ×÷{d.size_factor:g} "
            f"of the supplemental's value (a wider, stated tolerance: the scenes are rebuilt and the "
            f"supplemental timed GPUs), a weight within {d.alpha:g}, and the row is inconclusive where "
            f"the interval straddles a bound or has no error. A best (the captions' \"can achieve\") "
            f"reads only the supplemental's method, chooses its render on the first seed and reports it on "
            f"the others, with the same pixel-wise error over those. Each ε_rel is read three ways: per "
            f"sample (the method, free of any clock), timed (this machine's clock) and by rays (a cost "
            f"free of the machine); a caption's number, timed, has no per-sample row. The tally counts "
            f"each distinct claim once (an ordering and a size on one measurement are two) and leaves "
            f"out the rows that are not comparable, not applicable, true by construction, or whose "
            f"verdict differs between the supplemental's own printed ε_rel and its printed V and T.")


def assumptions(settings: Settings) -> str:
    """What the run assumes where the supplemental is silent: the paper budget's value
    (data/supplemental.yaml), this budget's where it has one, and why."""
    budget, paper = settings.budget, settings.budgets["paper"]
    parts = []
    for name, fact in supplemental.facts()["assumed"].items():
        value = (f"{paper.value(name)} in the paper budget, {budget.value(name)} in this one"
                 if paper.has(name) else fact["value"])
        parts.append(f"{name.replace('_', ' ')}, {value} ({' '.join(fact['why'].split())})")
    return "Assumed where the supplemental is silent: " + "; ".join(parts) + "."


def caption(settings: Settings, spec: ClaimsSpec) -> str:
    """The claims table's caption: how the verdicts were reached."""
    return (f"The supplemental's claims decided on this run ({settings.budget_name} budget). Reproduced: "
            f"mean over the seeds ± its standard error, with its degrees of freedom (df). "
            f"{rule_statement(spec)} Each note says where the budget renders otherwise than the "
            f"supplemental states, and each not-reproduced row has its cause. {assumptions(settings)} "
            f"localbalance/data/claims.yaml says how each is read.")


def _rst(text: str) -> str:
    return re.sub(r"([\\`*|_])", r"\\\1", str(text))


def glance_and_folded(rows: Sequence[dict]) -> tuple[list, list[tuple[dict, list[tuple[str, str]]]]]:
    """The claims table at a glance (GLANCE's columns) and, per row, its folded cells
    (FOLDED's: title, text), those with something to say."""
    column = {c.key: c for c in CLAIM_COLUMNS}
    folded = [(r, [(column[k].title, column[k].cell(r)) for k in FOLDED if column[k].cell(r) != "–"]) for r in rows]
    return [column[k] for k in GLANCE], folded


def report_page(rows: Sequence[dict], settings: Settings, spec: ClaimsSpec) -> str:
    """The report's front page (reStructuredText): the claims at a glance, each row's
    source, rule, cause and note below it, linked to its figure."""
    counts = tally(rows)
    glance, folded = glance_and_folded(rows)
    lines = [f"{len(rows)} rows, {sum(counts.values())} distinct claims: "
             + ", ".join(f"{n} {v}" for v, n in counts.items()) + ".", "", _rst(caption(settings, spec)), "",
             ".. list-table::", "   :header-rows: 1", "   :widths: 4 50 12 16 6 12", ""]
    lines += ["   * - " + "\n     - ".join(c.title for c in glance)]
    for r in rows:
        lines.append("   * - " + "\n     - ".join(_rst(c.cell(r)) if c.key != "verdict" else c.cell(r)
                                                    for c in glance))
    lines += ["", "**Each row's source, rule, cause and note**", ""]
    for r, cells in folded:
        lines.append(f"**#{r['id']}** (`{r['figure']}.png`_) " + "; ".join(f"*{t}*: {_rst(v)}" for t, v in cells))
        lines.append("")
    return "\n".join(lines) + "\n"


def write_claims(plan: Plan, table_paths: Mapping[str, str | os.PathLike], stem: str | os.PathLike,
                 spec_path: str | os.PathLike | None = None,
                 study_paths: Mapping[str, Mapping[str, str | os.PathLike]] | None = None) -> list[dict]:
    """Decide every claim of the plan's figures on the tables ({stem: CSV path}, the validation table's among
    them) and the committed studies' ({study: {stem: CSV path}}, every study of the claims
    file; None: the claims without them); write ``stem``.csv, .md, .tex and the report's
    page ``stem``.rst."""
    spec = load(spec_path)
    studies = None if study_paths is None else {name: {s: read_table(p) for s, p in paths.items()}
                                                for name, paths in study_paths.items()}
    rows = evaluate(plan, {s: read_table(p) for s, p in table_paths.items()}, spec, studies)
    write_table(rows, CLAIM_COLUMNS, stem, caption(plan.settings, spec))
    write_text(f"{os.fspath(stem)}.rst", report_page(rows, plan.settings, spec))
    return rows
