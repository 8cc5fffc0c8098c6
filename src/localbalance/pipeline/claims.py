"""The supplemental's claims (the package's data/claims.yaml, which says how each is read
and decided), decided on the tables of a run: one row per claim with the supplemental's
value, the reproduced one (mean over the seeds) and its standard error, the rule and the
verdict. Also what the claims' own quantities table (measure/masks.py) must read.

Pure Python: the DAG is built without Mitsuba, Dr.Jit or the render folders.
"""

from __future__ import annotations

import itertools
import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from importlib.resources import files
from pathlib import Path

import yaml

from ..files.atomic import write_text
from . import catalogue
from .tables import Column, read_table, write_table

DEFAULT_PATH = files("localbalance") / "data" / "claims.yaml"
CLAIMS_STEM, QUANTITIES_STEM = "claims", "claim_quantities"
VERDICTS = ("reproduced", "not reproduced", "inconclusive")
REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = VERDICTS
RULES = ("size", "near", "above", "below", "at_least")
FIGURE_TABLES = ("curves", "renders", "three_strategies")   # keys of config scene_settings
TABLES = FIGURE_TABLES + ("quantities",)
LINKS = ("scenes", "convergence", "colormap")                # figure kinds a row may link to
BEST = {"max": max, "min": min}
# A claim on ε_rel is two rows: the timed ε (the supplemental's) and the per-sample one
VERSIONS = {"epsilon_rel": (("timed", "epsilon_rel"), ("per sample", "epsilon_rel_per_sample"))}
UNITS = {"epsilon_rel": "%", "epsilon_rel_per_sample": "%", "direct_light_share": "%",
         "direct_pixel_share": "%", "V": "g"}

_CLAIM_KEYS = {"claim", "group", "source", "each", "quantity", "rule", "than", "value",
               "supplemental", "figure"}
_QUANTITY_KEYS = {"table", "scene", "exclude", "render", "key", "best"}
_RENDER_KEYS = {"learning", "K", "name", "strategies"}


class ClaimError(ValueError):
    """claims.yaml or a table does not fit: the message names the claim and what is wrong."""


# ----------------------------------------------------------------------- the claims file

def load(path: str | os.PathLike | None = None) -> dict:
    """claims.yaml (the package's by default), checked: ClaimError naming the entry."""
    path = Path(path) if path is not None else DEFAULT_PATH
    spec = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(spec, dict) or set(spec) != {"decision", "printed", "claims"}:
        raise ClaimError(f"{path}: needs exactly the keys decision, printed, claims")
    for entry in spec["claims"]:
        _check_entry(entry)
    return spec


def _check_entry(entry: dict) -> None:
    name = entry.get("claim", "?")

    def fail(what):
        raise ClaimError(f"claim {name!r}: {what}")

    for missing in ("claim", "group", "source", "quantity", "rule"):
        if missing not in entry:
            fail(f"needs '{missing}'")
    if set(entry) - _CLAIM_KEYS:
        fail(f"unknown keys {sorted(set(entry) - _CLAIM_KEYS)}; allowed: {sorted(_CLAIM_KEYS)}")
    rule = entry["rule"]
    if rule not in RULES:
        fail(f"rule {rule!r}; allowed: {', '.join(RULES)}")
    needs = {"size": set(), "near": {"value"}, "at_least": {"value"}, "above": {"than"}, "below": {"than"}}[rule]
    given = {k for k in ("than", "value") if k in entry}
    if given != needs:
        fail(f"rule {rule} takes {sorted(needs) or 'neither than nor value'}, got {sorted(given)}")
    if entry.get("figure") not in (None, "renders", *LINKS):
        fail(f"figure {entry['figure']!r}; allowed: renders, {', '.join(LINKS)}")
    for q in (entry["quantity"], entry.get("than")):
        if isinstance(q, dict):
            if set(q) - _QUANTITY_KEYS or not {"table", "scene", "render", "key"} <= set(q):
                fail(f"a quantity needs table, scene, render, key (and may have exclude, best), got {sorted(q)}")
            if q["table"] not in TABLES:
                fail(f"table {q['table']!r}; allowed: {', '.join(TABLES)}")
            if set(q["render"]) - _RENDER_KEYS:
                fail(f"render keys {sorted(set(q['render']) - _RENDER_KEYS)}; allowed: {sorted(_RENDER_KEYS)}")
            if q.get("best") not in (None, *BEST):
                fail(f"best {q['best']!r}; allowed: {', '.join(BEST)}")


@dataclass(frozen=True)
class Quantity:
    """What one side of a claim reads: ``key`` of the rows of ``table`` (of each of
    ``scenes``) that match the render; with ``best`` the best of them."""

    table: str
    scenes: tuple[str, ...]
    key: str
    learning: str | None = None
    K: int | None = None
    name: str | None = None
    strategies: tuple[int, ...] = (2,)
    best: str | None = None


@dataclass(frozen=True)
class Claim:
    """One row of the claims table, resolved for a configuration."""

    claim: str
    group: str
    source: str
    rule: str
    quantity: Quantity
    figure: str                           # the catalogue's figure the row links to
    than: float | Quantity | None = None
    value: float | None = None
    supplemental: float | None = None     # given by the claims file (else from `printed`)
    version: str = ""                     # timed | per sample, for ε_rel


class _Keep(dict):
    def __missing__(self, key):
        return "{" + key + "}"


def _fill(item, values: Mapping):
    """``item`` with {placeholders} of its strings filled in (others kept for later)."""
    if isinstance(item, str):
        return item.format_map(_Keep(values))
    if isinstance(item, list):
        return [_fill(v, values) for v in item]
    if isinstance(item, dict):
        return {k: _fill(v, values) for k, v in item.items()}
    return item


def _has_table(config: dict, table: str, scene: str) -> bool:
    return table == "quantities" or bool(config["scene_settings"][scene].get(table))


def _scenes(config: dict, table: str, scene, exclude=()) -> tuple[str, ...]:
    """The configured scenes a quantity reads: "*" every one that has the table, else the named one."""
    if scene == "*":
        return tuple(s for s in config["scenes"] if _has_table(config, table, s) and s not in exclude)
    return (scene,)


def _quantity(config: dict, q: dict) -> Quantity:
    render = q["render"]
    strategies = render.get("strategies", 3 if q["table"] == "three_strategies" else 2)
    return Quantity(q["table"], _scenes(config, q["table"], q["scene"], q.get("exclude", ())), q["key"],
                    render.get("learning"), int(render["K"]) if "K" in render else None, render.get("name"),
                    tuple(strategies) if isinstance(strategies, list) else (int(strategies),), q.get("best"))


def _needs(entry: dict) -> set[str]:
    """The tables of a scene that an entry reads or links to (a scene without one has no instance)."""
    needs = {q["table"] for q in (entry["quantity"], entry.get("than")) if isinstance(q, dict)}
    return needs | ({"renders"} if entry.get("figure") == "renders" else set())


def _each(config: dict, entry: dict) -> list[dict]:
    """The placeholder values of every instance of an entry, in the order of its ``each``."""
    axes = dict(entry.get("each", {}))
    if "scene" in axes:
        scenes = axes["scene"]
        if scenes == "*":
            scenes = config["scenes"]
        elif scenes == "convergence":
            scenes = [config["convergence_scene"]]
        # the configured scenes, and only where they have what the entry reads
        axes["scene"] = [s for s in scenes if s in config["scenes"]
                         and all(_has_table(config, t, s) for t in _needs(entry))]
    return [dict(zip(axes, combo)) for combo in itertools.product(*axes.values())]


def figure_name(catalogue_figures: Mapping, config: dict, table: str, scene: str) -> str:
    """The catalogue's figure of a scene's table kind (curves, renders, three_strategies)."""
    fig = config["scene_settings"][scene].get(table)
    if fig not in catalogue_figures:
        raise ClaimError(f"scene {scene} has no {table} figure in config scene_settings")
    return fig


def _link(catalogue_figures: Mapping, config: dict, entry: dict, q: Quantity) -> str:
    role = entry.get("figure")
    if role in LINKS:
        found = [name for name, f in catalogue_figures.items() if f.kind == role]
        if len(found) != 1:
            raise ClaimError(f"claim {entry['claim']!r}: {len(found)} figures of kind {role}")
        return found[0]
    return figure_name(catalogue_figures, config, role or q.table, q.scenes[0])


def paper_figure(name: str) -> str:
    """"Fig. 6" of the catalogue's fig06 (the catalogue numbers the supplemental's figures so)."""
    return f"Fig. {int(name[3:])}"


def resolve(config: dict, spec: dict | None = None) -> list[Claim]:
    """Every claim of the configured scenes, in the file's order: ``each`` expanded, ε_rel
    claims split into their timed and per-sample rows."""
    spec = spec if spec is not None else load()
    cat = catalogue.figures(config)
    out = []
    for entry in spec["claims"]:
        for values in _each(config, entry):
            e = _fill(entry, values)
            q = _quantity(config, e["quantity"])
            if not q.scenes:
                continue
            than = _quantity(config, e["than"]) if isinstance(e.get("than"), dict) else e.get("than")
            figure = _link(cat, config, e, q)
            supplemental = e.get("supplemental")
            if isinstance(supplemental, dict):
                supplemental = supplemental[values["scene"]]
            said = "–" if supplemental is None else (f"{100 * supplemental:g} %" if _unit(q.key) == "%"
                                                     else f"{supplemental:g}")
            text = e["claim"].format_map(_Keep(supplemental=said))
            source = e["source"].format_map(_Keep(figure=paper_figure(figure)))
            base = Claim(text, e["group"], source, e["rule"], q, figure, than, e.get("value"),
                         supplemental)
            versions = VERSIONS.get(q.key)
            if versions is None:
                out.append(base)
                continue
            for version, key in versions:
                out.append(replace(base, claim=f"{text}, {version}", version=version,
                                   quantity=replace(q, key=key),
                                   than=replace(than, key=key) if isinstance(than, Quantity) else than,
                                   supplemental=supplemental if version == "timed" else None))
    names = [c.claim for c in out]
    if len(set(names)) != len(names):
        raise ClaimError(f"claims repeat: {sorted({n for n in names if names.count(n) > 1})}")
    return out


# ----------------------------------------------------------------------- what the claims read

def table_stem(catalogue_figures: Mapping, config: dict, table: str, scene: str) -> str:
    """The file stem (in figures/{budget}/) of a scene's table of a kind."""
    if table == "quantities":
        return QUANTITIES_STEM
    return catalogue_figures[figure_name(catalogue_figures, config, table, scene)].stem


def figure_tables(config: dict, claims: Sequence[Claim]) -> list[str]:
    """The stems of the figure tables the claims read, in catalogue order."""
    cat = catalogue.figures(config)
    stems = {table_stem(cat, config, q.table, s) for c in claims
             for q in (c.quantity, c.than) if isinstance(q, Quantity) and q.table != "quantities"
             for s in q.scenes}
    return [f.stem for f in cat.values() if f.stem in stems]


def _configuration(scene: str, name: str) -> dict:
    r = catalogue.parse(name)
    return {"scene": scene, "name": name, "strategies": r.strategies, "learning": r.learning,
            "learn_spp": r.M, "iterations": r.K}


def quantity_plan(config: dict, root: str) -> dict:
    """What the claims' own quantities table reads (render folders under ``root``):

    - ``renders``: per series of the figures the claims read (curves, renders, three
      strategies, convergence), its render at its largest K on every seed it has:
      its configuration (scene, name, strategies, learning, learn_spp, iterations), ``folders``
      and ``masks``: whether it is an α map's (two strategies, the shown M, α₀ = 0.5);
    - ``convergence``: the convergence figure's renders at its largest K, by α₀, on the
      seeds every α₀ has: its configuration (at α₀ = 0.5) and ``folders: {α₀: [...]}``;
    - ``jobs``: the series folders (job outputs) of all of them.
    """
    budget = config["budgets"][config["budget"]]
    plan = catalogue.plan(config)
    tables = {config["scene_settings"][s].get(k) for s in config["scenes"] for k in FIGURE_TABLES}
    figs = [f for name, f in plan.figures.items() if name in tables or f.kind == "convergence"]
    largest: dict[tuple[str, str], str] = {}
    for fig in figs:
        for scene, name in fig.rows():
            r = catalogue.parse(name)
            if r.learning == "none":
                continue
            key = (scene, r.series)
            if key not in largest or catalogue.parse(largest[key]).K < r.K:
                largest[key] = name
    renders, jobs = [], set()
    for (scene, _), name in largest.items():
        r = catalogue.parse(name)
        seeds = plan.seeds(scene, name)
        renders.append({
            **_configuration(scene, name),
            "folders": [plan.render_folder(root, scene, s, name) for s in seeds],
            "masks": (r.strategies == 2 and r.M == catalogue.shown_learn_spp(budget, scene)
                      and r.alpha0 == catalogue.ALPHA_REF and r.spp is None and r.film is None),
        })
        jobs |= {plan.job_folder(root, scene, s, name) for s in seeds}
    conv = next(f for f in figs if f.kind == "convergence")
    scene = conv.scenes[0]
    names = [n for s, n in conv.rows() if catalogue.parse(n).learning != "none"]
    K = max(catalogue.parse(n).K for n in names)
    at_K = {catalogue.parse(n).alpha0: n for n in names if catalogue.parse(n).K == K}
    common = sorted(set.intersection(*(set(plan.seeds(scene, n)) for n in at_K.values())))
    convergence = {**_configuration(scene, at_K[catalogue.ALPHA_REF]),
                   "folders": {a0: [plan.render_folder(root, scene, s, n) for s in common]
                               for a0, n in sorted(at_K.items())}}
    jobs |= {plan.job_folder(root, scene, s, n) for n in at_K.values() for s in common}
    return {"renders": renders, "convergence": convergence, "jobs": sorted(jobs)}


# ----------------------------------------------------------------------- reading a quantity

@dataclass(frozen=True)
class Reading:
    """A quantity's value and standard error (None: the table has no error for it), the
    row it came from, and the K the quantity asked for."""

    value: float
    se: float | None
    row: dict
    K: int | None


def _number(value) -> float:
    """A table's value as a number; NaN for none, or for a word in its place ("not timed")."""
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else math.nan


def _rows(q: Quantity, tables: Mapping[str, list[dict]], cat: Mapping, config: dict) -> list[dict]:
    rows = []
    for scene in q.scenes:
        stem = table_stem(cat, config, q.table, scene)
        if stem not in tables:
            raise ClaimError(f"table {stem} is not among the tables given ({', '.join(sorted(tables))})")
        rows += [r for r in tables[stem] if r["scene"] == scene]
    return rows


def _papers(name: str) -> bool:
    """Whether a render is of the supplemental's method: Newton on V from α₀ = 0.5."""
    r = catalogue.parse(name)
    return (r.alpha0, r.learner, r.objective) == (catalogue.ALPHA_REF, catalogue.NEWTON, catalogue.VARIANCE)


def _nearest_K(rows: list[dict], K: int) -> list[dict]:
    """Per scene, the rows of the largest K not above ``K`` (the smallest K when all are above)."""
    out = []
    for scene in dict.fromkeys(r["scene"] for r in rows):
        ks = sorted({r["iterations"] for r in rows if r["scene"] == scene})
        k = max([k for k in ks if k <= K] or ks[:1])
        out += [r for r in rows if r["scene"] == scene and r["iterations"] == k]
    return out


def read(q: Quantity, tables: Mapping[str, list[dict]], config: dict, claim: str = "",
         cat: Mapping | None = None) -> Reading:
    """Read a quantity from the tables ({stem: rows of read_table}): ClaimError when its
    rows or its key are missing, or when it names more than one row without ``best``."""
    cat = cat if cat is not None else catalogue.figures(config)
    budget = config["budgets"][config["budget"]]
    rows = _rows(q, tables, cat, config)
    if q.name is not None:
        rows = [r for r in rows if r["name"] == q.name]
    else:
        rows = [r for r in rows if r.get("strategies") in q.strategies
                and (q.best is not None or _papers(r["name"]))]   # a best is of every matching row
        if q.learning is not None:
            rows = [r for r in rows if r["learning"] == q.learning]
        if q.learning in ("direct", "global") and q.best is None:
            rows = [r for r in rows if r["learn_spp"] == catalogue.shown_learn_spp(budget, r["scene"])]
        if q.K is not None and rows:
            rows = _nearest_K(rows, q.K)
    if not rows:
        raise ClaimError(f"claim {claim!r}: no row of {q.table} ({', '.join(q.scenes)}) matches {q}")
    if any(q.key not in r for r in rows):
        raise ClaimError(f"claim {claim!r}: the {q.table} table has no column {q.key!r}")
    if q.best is None:
        if len(rows) != 1:
            raise ClaimError(f"claim {claim!r}: {len(rows)} rows match {q} "
                             f"({', '.join(r['name'] for r in rows)}); name one, or take the best")
        row = rows[0]
    else:   # the best of the rows with the most seeds (and a value)
        most = max(r.get("seeds") or 0 for r in rows)
        valued = [r for r in rows if (r.get("seeds") or 0) == most and not math.isnan(_number(r[q.key]))]
        if not valued:
            return Reading(math.nan, math.nan, rows[0], q.K)
        row = BEST[q.best](valued, key=lambda r: _number(r[q.key]))
    se_key = f"{q.key}_se"
    return Reading(_number(row[q.key]), _number(row[se_key]) if se_key in row else None, row, q.K)


# ----------------------------------------------------------------------- the supplemental's values

def _printed_value(key: str, entry: dict, reference: dict) -> float | None:
    if key == "epsilon_rel":
        return entry["epsilon_rel"] / 100.0
    if key == "epsilon_rel_per_sample":
        return reference["V"] / entry["V"]
    if key == "V":
        return entry["V"]
    return None


def paper_value(q: Quantity, printed: Mapping) -> float | None:
    """The supplemental's value of a quantity from the numbers Figs. 6–10 print (a curves
    table reads those of the scene's renders figure); None where it prints none."""
    if q.table == "quantities":
        return None
    block = printed["three_strategies" if q.table == "three_strategies" else "renders"]
    values = []
    for scene in q.scenes:
        if scene not in block:
            return None
        figure = block[scene]
        if q.learning == "none":
            entries = [figure["reference"]]
        elif q.learning in figure:
            columns = figure[q.learning]
            entries = [columns[q.K]] if q.K is not None else list(columns.values())
        else:
            return None
        values += [_printed_value(q.key, e, figure["reference"]) for e in entries]
    if not values or None in values:
        return None
    if q.best is None and len(values) != 1:
        raise ClaimError(f"{q}: the supplemental prints {len(values)} values; take the best")
    return BEST[q.best](values) if q.best else values[0]


def supplemental_value(claim: Claim, printed: Mapping) -> float | None:
    """The supplemental's value of the row: of its quantity, or of the difference of its two."""
    left = claim.supplemental if claim.supplemental is not None else paper_value(claim.quantity, printed)
    if isinstance(claim.than, Quantity):
        right = paper_value(claim.than, printed)
        return None if left is None or right is None else left - right
    return left


# ----------------------------------------------------------------------- the verdict

def verdict(kind: str, x: float, se: float | None, z: float, low: float = -math.inf,
            high: float = math.inf) -> str:
    """Decide x ± z·se: ``band`` (inside [low, high]), ``above`` low, ``below`` high, or
    ``at_least`` low (no standard error: x is exact). Inconclusive when the interval
    straddles a bound, or without a value or a standard error."""
    if math.isnan(x):
        return INCONCLUSIVE
    if kind == "at_least":
        return REPRODUCED if x >= low else NOT_REPRODUCED
    if se is None or math.isnan(se):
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


def _unit(key: str) -> str:
    return UNITS.get(key, "α")


def _missing(value) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def _format(value, unit: str, sign: bool = False) -> str:
    """A value in its unit: % and pp (of a fraction), g (3 digits), α (3 decimals)."""
    if _missing(value):
        return "–"
    plus = "+" if sign else ""
    if unit in ("%", "pp"):
        return f"{100 * value:{plus}.1f} {unit}"
    return f"{value:{plus}.3g}" if unit == "g" else f"{value:{plus}.3f}"


def _format_se(se, unit: str) -> str:
    return f"{100 * se:.1f}" if unit in ("%", "pp") else f"{se:.2g}" if unit == "g" else f"{se:.3f}"


def _budget_note(claim: Claim, reading: Reading, config: dict) -> list[str]:
    """Where the budget renders the row otherwise than the supplemental (the paper budget)."""
    budget, paper = config["budgets"][config["budget"]], config["budgets"]["paper"]
    row, q, notes = reading.row, claim.quantity, []
    on_renders = q.table != "quantities" or row.get("learning") not in (None, "")
    pairs = [("film resolution", budget["resolution"], paper["resolution"])]
    if on_renders:
        pairs.insert(0, ("N", budget["spp"], paper["spp"]))
    pairs.append(("max_depth", budget.get("max_depth"), paper.get("max_depth")))
    if on_renders and row.get("learning") in ("direct", "global") and q.best is None:
        pairs.append(("M", row["learn_spp"], catalogue.shown_learn_spp(paper, row["scene"])))
    if reading.K is not None and row.get("iterations") is not None:
        pairs.append(("K", row["iterations"], reading.K))
    notes += [f"{name} = {b} (supplemental: {p})" for name, b, p in pairs if b != p]
    if q.best is not None and row.get("learning") not in (None, ""):
        notes.append(f"best: {row['scene']} M = {row['learn_spp']}, K = {row['iterations']}")
    return notes


def bounds(claim: Claim, supplemental: float | None, decision: dict, unit: str = "α"):
    """(kind, low, high, the rule in words) of a claim's verdict (see ``verdict``)."""
    z = decision["z"]
    if claim.rule == "size":
        if supplemental is None:
            raise ClaimError(f"claim {claim.claim!r}: a size claim needs the supplemental's value")
        f = decision["size_factor"]
        return "band", supplemental / f, supplemental * f, f"within ×÷{f:g} of the supplemental's, at {z:g} SE"
    if claim.rule == "near":
        a = decision["alpha"]
        return "band", claim.value - a, claim.value + a, f"within {claim.value:g} ± {a:g}, at {z:g} SE"
    if claim.rule == "at_least":
        r = decision["rounding"]
        return "at_least", claim.value - r, math.inf, f"at least {claim.value:g} (to {r:g})"
    difference = isinstance(claim.than, Quantity)
    bound = 0.0 if difference else float(claim.than)
    what = "the difference" if difference else "the value"
    return claim.rule, bound, bound, f"{what} {claim.rule} {_format(bound, unit)}, at {z:g} SE"


def decide(claim: Claim, tables: Mapping[str, list[dict]], config: dict, spec: dict,
           cat: Mapping | None = None) -> dict:
    """The claims table's row of one claim."""
    cat = cat if cat is not None else catalogue.figures(config)
    decision = spec["decision"]
    z = decision["z"]
    reading = read(claim.quantity, tables, config, claim.claim, cat)
    x, se, unit = reading.value, reading.se, _unit(claim.quantity.key)
    notes = _budget_note(claim, reading, config)
    supplemental = supplemental_value(claim, spec["printed"])
    other = None
    if isinstance(claim.than, Quantity):
        other = read(claim.than, tables, config, claim.claim, cat)
        x -= other.value
        se = None if se is None or other.se is None else math.hypot(se, other.se)
        unit = "pp" if unit == "%" else unit
        notes += [n for n in _budget_note(claim, other, config) if n.startswith("best")]
    kind, low, high, rule = bounds(claim, supplemental, decision, unit)
    result = verdict(kind, x, se, z, low, high)
    words = [r.row[q.key] for r, q in ((reading, claim.quantity), (other, claim.than))
             if r is not None and isinstance(r.row.get(q.key), str)]
    if words:
        notes.append(f"no value: {', '.join(dict.fromkeys(words))}")
    elif math.isnan(x):
        notes.append("no value (an empty mask, or not measured)")
    elif result == INCONCLUSIVE and (se is None or math.isnan(se)) and kind != "at_least":
        notes.append("no standard error (a single seed)")
    if claim.version == "per sample" and supplemental is not None:
        printed_in = (f" printed in {paper_figure(figure_name(cat, config, 'renders', claim.quantity.scenes[0]))}"
                      if claim.quantity.table == "curves" else " of the V it prints")
        notes.append(f"the supplemental's per-sample value: {'the best ' if claim.quantity.best else ''}"
                     f"V_ref / V{printed_in}")
    return {"claim": claim.claim, "group": claim.group, "source": claim.source,
            "supplemental": supplemental, "reproduced": x, "se": se, "rule": rule, "verdict": result,
            "note": "; ".join(notes), "figure": cat[claim.figure].stem, "unit": unit}


def evaluate(config: dict, tables: Mapping[str, list[dict]], spec: dict | None = None) -> list[dict]:
    """Every claim's row, decided on ``tables`` ({stem: rows of read_table})."""
    spec = spec if spec is not None else load()
    cat = catalogue.figures(config)
    return [decide(c, tables, config, spec, cat) for c in resolve(config, spec)]


# ----------------------------------------------------------------------- the claims table

class _Cell(Column):
    """A column whose value a row may lack (a claim the supplemental gives no number for, a
    quantity a row has not): an empty CSV cell, "–" in Markdown and LaTeX."""

    def value(self, row: dict) -> object:
        return row.get(self.key)

    def values(self, row: dict) -> list[object]:
        return [row.get(k) for k in self.keys()]

    def cell(self, row: dict) -> str:
        value = row.get(self.key)
        if _missing(value):
            return "–"
        se = row.get(f"{self.key}_se") if self.se else None
        return self.fmt(value) if _missing(se) else f"{self.fmt(value)} ± {self.fmt(se)}"


class _Value(_Cell):
    """A number in the row's unit (CSV: exact)."""

    def cell(self, row: dict) -> str:
        return _format(row.get(self.key), row["unit"], sign=row["unit"] == "pp")


class _Measured(_Cell):
    """``reproduced`` ± ``se`` in the row's unit (CSV: the two and the unit)."""

    def keys(self) -> list[str]:
        return ["reproduced", "se", "unit"]

    def cell(self, row: dict) -> str:
        unit, text = row["unit"], _format(row["reproduced"], row["unit"], sign=row["unit"] == "pp")
        if _missing(row.get("se")) or text == "–":
            return text
        if unit in ("%", "pp"):
            return f"{text.removesuffix(' ' + unit)} ± {_format_se(row['se'], unit)} {unit}"
        return f"{text} ± {_format_se(row['se'], unit)}"


CLAIM_COLUMNS = (
    _Cell("claim", "claim"),
    _Cell("group", "group"),
    _Cell("source", "source"),
    _Value("supplemental", "supplemental"),
    _Measured("reproduced", "reproduced"),
    _Cell("rule", "rule"),
    _Cell("verdict", "verdict", lambda v: v if v == REPRODUCED else f"**{v}**"),
    _Cell("note", "note"),
    _Cell("figure", "figure"),
)


def _in(unit: str):
    return lambda value: _format(value, unit)


# The claims' own quantities table (measure/masks.py): per scene its ground truths' row,
# per render the weights over the masks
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
    *(_Cell(f"pixels_{m}", f"pixels {m}") for m in ("lit", "unlit", "indirect", "direct")),
    *(_Cell(f"alpha_{m}", f"α, {m}", _in("α"), se=True) for m in ("unlit", "indirect", "direct")),
    _Cell("clamp_distance_direct", "α's distance to the clamp, direct", _in("α"), se=True),
    _Cell("alpha0_spread", "spread of α over α₀", _in("α"), se=True),
    _Cell("weight_min", "smallest weight", lambda v: "–" if _missing(v) else f"{v:.4f}"),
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


def caption(config: dict, spec: dict) -> str:
    """The claims table's caption: how the verdicts were reached."""
    d = spec["decision"]
    return (f"The supplemental's claims decided on this run ({config['budget']} budget). Reproduced: "
            f"mean over the seeds ± its standard error. Orderings are decided at {d['z']:g} standard "
            f"errors; sizes within a factor {d['size_factor']:g} either way of the supplemental's value "
            f"(the scenes are rebuilt and the supplemental timed GPUs, so sizes get a wider tolerance "
            f"than orderings), weights within {d['alpha']:g}; inconclusive where the interval "
            f"straddles a bound or has no standard error. Each note says where the budget renders "
            f"otherwise than the supplemental. localbalance/data/claims.yaml says how each is read.")


def _rst(text: str) -> str:
    return re.sub(r"([\\`*|_])", r"\\\1", str(text))


def report_page(rows: Sequence[dict], config: dict, spec: dict) -> str:
    """The report's front-page table (reStructuredText): every claim, linked to its figure."""
    counts = ", ".join(f"{sum(r['verdict'] == v for r in rows)} {v}" for v in VERDICTS)
    lines = [f"{len(rows)} claims: {counts}.", "", _rst(caption(config, spec)), "",
             ".. list-table::", "   :header-rows: 1", ""]
    lines += ["   * - " + "\n     - ".join(("claim", "source", "supplemental", "reproduced", "rule",
                                             "verdict", "note"))]
    column = {c.key: c for c in CLAIM_COLUMNS}
    for r in rows:
        cells = [_rst(r["claim"]), f"{_rst(r['source'])} (`{r['figure']}.png`_)",
                 _rst(column["supplemental"].cell(r)), _rst(column["reproduced"].cell(r)),
                 _rst(r["rule"]), r["verdict"] if r["verdict"] == REPRODUCED else f"**{r['verdict']}**",
                 _rst(r["note"]) or "–"]
        lines.append("   * - " + "\n     - ".join(cells))
    return "\n".join(lines) + "\n"


def write_claims(config: dict, table_paths: Mapping[str, str | os.PathLike], stem: str | os.PathLike,
                 spec_path: str | os.PathLike | None = None) -> list[dict]:
    """Decide every claim on the tables ({stem: CSV path}); write ``stem``.csv, .md, .tex
    and the report's page ``stem``.rst."""
    spec = load(spec_path)
    rows = evaluate(config, {s: read_table(p) for s, p in table_paths.items()}, spec)
    write_table(rows, CLAIM_COLUMNS, stem, caption(config, spec))
    write_text(f"{os.fspath(stem)}.rst", report_page(rows, config, spec))
    return rows
