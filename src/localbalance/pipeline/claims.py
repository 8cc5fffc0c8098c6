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

from scipy.stats import norm
from scipy.stats import t as student_t

from .. import supplemental
from ..files.atomic import write_text
from ..measure.masks import MASKS
from ..vocabulary import LEARNED_MODES, Row
from .names import ALPHA_REF, NEWTON, VARIANCE, parse
from .plan import Plan, Settings, build_plan, figure_of, shown_learn_spp
from ..files.tables import Column, missing, read_table, write_table

DEFAULT_PATH = files("localbalance") / "data" / "claims.yaml"
CLAIMS_STEM, QUANTITIES_STEM, VALIDATION_STEM = "claims", "claim_quantities", "validation"
# Decided verdicts (counted in the tally), then those that are shown but not counted
DECIDED = ("reproduced", "not reproduced", "inconclusive")
UNDECIDED = ("not comparable", "not applicable", "by construction")
VERDICTS = DECIDED + UNDECIDED
REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = DECIDED
NOT_COMPARABLE, NOT_APPLICABLE, BY_CONSTRUCTION = UNDECIDED
UNEXPLAINED = "unexplained"
RULES = ("size", "near", "above", "below", "at_least", "reaches")
FIGURE_TABLES = ("curves", "renders", "three_strategies")   # what a figure of one scene shows
KIND_TABLES = ("learners", "decomposition")                 # the one figure of that kind
OWN_GROUP = "The artifact's own claims"                      # claims of ours, not the supplemental's
TABLES = FIGURE_TABLES + KIND_TABLES + ("quantities",)
LINKS = ("scenes", "convergence", "colormap")                # figure kinds a row may link to
BEST = {"max": max, "min": min}
EXTREMES = {"smallest": min, "largest": max}                 # a render's M or film, among its rows
# A claim on ε_rel is two rows: the timed ε (the supplemental's) and the per-sample one
VERSIONS = {"epsilon_rel": (("timed", "epsilon_rel"), ("per sample", "epsilon_rel_per_sample"))}
PER_SAMPLE_KEY, TIMED_KEY = "epsilon_rel_per_sample", "epsilon_rel"
AT_STATED_N = Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N         # per sample at the supplemental's N
RATIO_KEYS = {"epsilon_rel", "epsilon_rel_per_sample", AT_STATED_N, "epsilon_rel_weights", "epsilon_rel_rays",
              "direct_light_share", "direct_pixel_share"}
UNITS = {**{k: "%" for k in RATIO_KEYS}, "V": "g",
         **{k: "α" for k in ("alpha_unlit", "alpha_indirect", "alpha_direct", "clamp_distance_direct",
                             "alpha0_spread", "weight_min")}}
# The mask whose pixels a quantity's key averages over (an empty mask: not applicable)
MASK_OF = {"alpha_unlit": "unlit", "alpha_indirect": "indirect", "alpha_direct": "direct",
           "clamp_distance_direct": "direct"}

_CLAIM_KEYS = {"claim", "group", "source", "each", "quantity", "rule", "than", "value",
               "supplemental", "figure", "not_comparable", "by_construction", "premise", "versions"}
_QUANTITY_KEYS = {"table", "scene", "exclude", "render", "key", "best"}
_RENDER_KEYS = {"learning", "K", "name", "strategies", "M", "learner", "objective", "film", "ceiling"}
_STUDY_KEYS = {"what", "folder", "scenes", "tables", "names", "shown_learn_spp", "seeds"}


class ClaimError(ValueError):
    """claims.yaml or a table does not fit: the message names the claim and what is wrong."""


# ----------------------------------------------------------------------- the claims file

def load(path: str | os.PathLike | None = None) -> dict:
    """claims.yaml (the package's by default), checked: ClaimError naming the entry."""
    path = Path(path) if path is not None else DEFAULT_PATH
    spec = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(spec, dict) or set(spec) != {"decision", "printed", "studies", "claims"}:
        raise ClaimError(f"{path}: needs exactly the keys decision, printed, studies, claims")
    for name, study in spec["studies"].items():
        if set(study) != _STUDY_KEYS:
            raise ClaimError(f"study {name!r}: needs exactly the keys {', '.join(sorted(_STUDY_KEYS))}")
        if set(study["tables"]) - set(TABLES):
            raise ClaimError(f"study {name!r}: tables {sorted(set(study['tables']) - set(TABLES))}; "
                             f"allowed: {', '.join(TABLES)}")
    for entry in spec["claims"]:
        _check_entry(entry)
    return spec


def _check_entry(entry: dict) -> None:
    name = entry.get("claim", "?")

    def fail(what):
        raise ClaimError(f"claim {name!r}: {what}")

    for key in ("claim", "group", "source", "quantity", "rule"):
        if key not in entry:
            fail(f"needs '{key}'")
    if set(entry) - _CLAIM_KEYS:
        fail(f"unknown keys {sorted(set(entry) - _CLAIM_KEYS)}; allowed: {sorted(_CLAIM_KEYS)}")
    rule = entry["rule"]
    if rule not in RULES:
        fail(f"rule {rule!r}; allowed: {', '.join(RULES)}")
    needs = {"size": set(), "near": {"value"}, "at_least": {"value"}, "above": {"than"}, "below": {"than"},
             "reaches": {"than"}}[rule]
    given = {k for k in ("than", "value") if k in entry}
    if given != needs:
        fail(f"rule {rule} takes {sorted(needs) or 'neither than nor value'}, got {sorted(given)}")
    if rule == "reaches" and not isinstance(entry["than"], dict):
        fail("rule reaches takes a quantity as 'than'")
    if "not_comparable" in entry and "by_construction" in entry:
        fail("is either not_comparable or by_construction, not both")
    allowed = [v for v, _ in VERSIONS.get(entry["quantity"].get("key"), ())]
    if set(entry.get("versions", allowed)) - set(allowed) or entry.get("versions") == []:
        fail(f"versions {entry['versions']!r}; allowed: some of {allowed} (for a key of {sorted(VERSIONS)})")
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
            for part in ("film", "M"):
                value = q["render"].get(part)
                if value is not None and value not in EXTREMES and (part == "film" or not isinstance(value, int)):
                    fail(f"render {part} {value!r}; allowed: {', '.join(EXTREMES)}{' or a number' * (part == 'M')}")


@dataclass(frozen=True)
class Quantity:
    """What one side of a claim reads: ``key`` of the rows of ``table`` (of each of
    ``scenes``) that match the render; with ``best`` the best of them. A render left
    unnamed is of the supplemental's method (Newton on V from α₀ = 0.5) unless
    ``learner`` or ``objective`` say otherwise, at the scene's shown M unless ``M`` says
    otherwise (any M for a best); ``film`` picks a film-study render, ``ceiling`` the
    learners' figure's converged ceiling."""

    table: str
    scenes: tuple[str, ...]
    key: str
    learning: str | None = None
    K: int | None = None
    name: str | None = None
    strategies: tuple[int, ...] = (2,)
    best: str | None = None
    M: int | str | None = None           # a number, or smallest | largest of the rows
    learner: str | None = None
    objective: str | None = None
    film: str | None = None
    ceiling: bool = False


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
    status: str | None = None             # NOT_COMPARABLE or BY_CONSTRUCTION, with its reason
    why: str = ""
    premise: str | None = None            # the claim (its row's words) this one rests on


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


def _kind_figure(catalogue_figures: Mapping, kind: str):
    """The catalogue's one figure of a kind (the learners', the film study's)."""
    found = [f for f in catalogue_figures.values() if f.kind == kind]
    if len(found) != 1:
        raise ClaimError(f"the catalogue has {len(found)} figures of kind {kind}; the claims read one")
    return found[0]


def _has_table(settings: Settings, table: str, scene: str, catalogue_figures: Mapping) -> bool:
    if table == "quantities":
        return True
    if table in KIND_TABLES:
        fig = _kind_figure(catalogue_figures, table)
        return scene in (fig.films if table == "decomposition" else fig.renders)
    return figure_of(catalogue_figures, table, scene) is not None


def _scenes(settings: Settings, table: str, scene, catalogue_figures: Mapping, exclude=()) -> tuple[str, ...]:
    """The configured scenes a quantity reads: "*" every one that has the table, else the named one."""
    if scene == "*":
        return tuple(s for s in settings.scenes
                     if _has_table(settings, table, s, catalogue_figures) and s not in exclude)
    return (scene,)


def _quantity(settings: Settings, q: dict, catalogue_figures: Mapping) -> Quantity:
    render = q["render"]
    strategies = render.get("strategies", 3 if q["table"] == "three_strategies" else 2)
    return Quantity(q["table"], _scenes(settings, q["table"], q["scene"], catalogue_figures, q.get("exclude", ())),
                    q["key"], render.get("learning"), int(render["K"]) if "K" in render else None,
                    render.get("name"), tuple(strategies) if isinstance(strategies, list) else (int(strategies),),
                    q.get("best"), render.get("M"), render.get("learner"),
                    render.get("objective"), render.get("film"), bool(render.get("ceiling", False)))


def _needs(entry: dict) -> set[str]:
    """The tables of a scene that an entry reads or links to (a scene without one has no instance)."""
    needs = {q["table"] for q in (entry["quantity"], entry.get("than")) if isinstance(q, dict)}
    return needs | ({"renders"} if entry.get("figure") == "renders" else set())


def _each(settings: Settings, entry: dict, printed: Mapping, catalogue_figures: Mapping) -> list[dict]:
    """The placeholder values of every instance of an entry, in the order of its ``each``.
    A size claim applies only to the scenes whose value the supplemental gives: a scene of
    one's own gets the orderings, never a size."""
    axes = dict(entry.get("each", {}))
    if "scene" in axes:
        scenes = axes["scene"]
        if scenes == "*":
            scenes = settings.scenes
        elif scenes == "convergence":
            scenes = list(figure_of(catalogue_figures, "convergence").scenes)
        given = entry.get("supplemental")
        stated = set(supplemental.stated("scenes"))
        # the configured scenes, and only where they have what the entry reads
        axes["scene"] = [s for s in scenes if s in settings.scenes
                         and all(_has_table(settings, t, s, catalogue_figures) for t in _needs(entry))
                         and (entry["rule"] != "size" or s in stated
                              and (s in given if isinstance(given, dict) else s in _printed_block(entry["quantity"]["table"], printed)))]
    return [dict(zip(axes, combo)) for combo in itertools.product(*axes.values())]


def _printed_block(table: str, printed: Mapping) -> Mapping:
    """The printed numbers of a table's kind: Fig. 10's for three strategies, else Figs. 6–9's."""
    return printed["three_strategies" if table == "three_strategies" else "renders"]


def figure_name(catalogue_figures: Mapping, settings: Settings, table: str, scene: str) -> str:
    """The catalogue's figure of a scene's table kind (curves, renders, three_strategies,
    or the one figure of a kind: learners, decomposition)."""
    if table in KIND_TABLES:
        return _kind_figure(catalogue_figures, table).name
    fig = figure_of(catalogue_figures, table, scene)
    if fig is None:
        raise ClaimError(f"scene {scene} has no {table} figure in config figures")
    return fig.name


def _link(catalogue_figures: Mapping, settings: Settings, entry: dict, q: Quantity) -> str:
    role = entry.get("figure")
    if role in LINKS:
        return _kind_figure(catalogue_figures, role).name
    return figure_name(catalogue_figures, settings, role or q.table, q.scenes[0])


def paper_figure(name: str) -> str:
    """"Fig. 6" of the catalogue's fig06 (the catalogue numbers the supplemental's figures so)."""
    return f"Fig. {int(name[3:])}"


def resolve(plan: Plan, spec: dict | None = None) -> list[Claim]:
    """Every claim of the plan's scenes, in the file's order: ``each`` expanded, ε_rel
    claims split into their timed and per-sample rows."""
    spec = spec if spec is not None else load()
    settings, cat = plan.settings, plan.figures
    out = []
    for entry in spec["claims"]:
        for values in _each(settings, entry, spec["printed"], cat):
            e = _fill(entry, values)
            q = _quantity(settings, e["quantity"], cat)
            if not q.scenes:
                continue
            than = _quantity(settings, e["than"], cat) if isinstance(e.get("than"), dict) else e.get("than")
            figure = _link(cat, settings, e, q)
            given = e.get("supplemental")
            if isinstance(given, dict):
                given = given[values["scene"]]
            said = "–" if given is None else (f"{100 * given:g} %" if _unit(q.key) == "%" else f"{given:g}")
            text = e["claim"].format_map(_Keep(supplemental=said))
            source = e["source"].format_map(_Keep(figure=paper_figure(figure)))
            status = NOT_COMPARABLE if "not_comparable" in e else BY_CONSTRUCTION if "by_construction" in e else None
            base = Claim(text, e["group"], source, e["rule"], q, figure, than, e.get("value"), given,
                         status=status, why=e.get("not_comparable", e.get("by_construction", "")),
                         premise=e.get("premise"))
            versions = VERSIONS.get(q.key)
            if versions is None:
                out.append(base)
                continue
            for version, key in versions:
                if version not in e.get("versions", [v for v, _ in versions]):
                    continue
                out.append(replace(base, claim=f"{text}, {version}", version=version,
                                   quantity=replace(q, key=key),
                                   than=replace(than, key=key) if isinstance(than, Quantity) else than,
                                   supplemental=given if version == "timed" else None))
    names = [c.claim for c in out]
    if len(set(names)) != len(names):
        raise ClaimError(f"claims repeat: {sorted({n for n in names if names.count(n) > 1})}")
    return out


# ----------------------------------------------------------------------- what the claims read

def table_stem(catalogue_figures: Mapping, settings: Settings, table: str, scene: str) -> str:
    """The file stem (in figures/{budget}/) of a scene's table of a kind."""
    if table == "quantities":
        return QUANTITIES_STEM
    return catalogue_figures[figure_name(catalogue_figures, settings, table, scene)].stem


def figure_tables(plan: Plan, claims: Sequence[Claim]) -> list[str]:
    """The stems of the figure tables the claims read, in catalogue order."""
    settings, cat = plan.settings, plan.figures
    stems = {table_stem(cat, settings, q.table, s) for c in claims
             for q in (c.quantity, c.than) if isinstance(q, Quantity) and q.table != "quantities"
             for s in q.scenes}
    return [f.stem for f in cat.values() if f.stem in stems]


def study_tables(spec: dict, plan: Plan, claims: Sequence[Claim]) -> dict[str, str]:
    """{study: {stem: CSV path}} of the committed studies' tables (the package's data) that
    the claims of their configured scenes read (the same stems as the run's own tables)."""
    settings, cat = plan.settings, plan.figures
    out = {}
    for name, study in spec["studies"].items():
        stems = {table_stem(cat, settings, q.table, s) for c in claims
                 for q in (c.quantity, c.than) if isinstance(q, Quantity) and _in_study(c, study)
                 for s in q.scenes}
        folder = package_path(study["folder"])
        out[name] = {stem: os.path.join(folder, f"{stem}.csv") for stem in sorted(stems)}
    return out


def package_path(relative: str) -> str:
    """A path of the package's data, relative to the working directory where the package
    lies in it (as Snakemake's inputs are), else absolute."""
    path = os.fspath(files("localbalance") / relative)
    return os.path.relpath(path) if not os.path.relpath(path).startswith("..") else path


def _configuration(scene: str, name: str) -> dict:
    r = parse(name)
    return {Row.SCENE: scene, Row.NAME: name, Row.STRATEGIES: r.strategies, Row.LEARNING: r.learning,
            Row.M: r.M, Row.K: r.K}


def quantity_plan(plan: Plan, root: str) -> dict:
    """What the claims' own quantities table reads (render folders under ``root``):

    - ``renders``: per series of the figures the claims read (curves, renders, three
      strategies, convergence), its render at its largest K on every seed it has:
      its configuration (scene, name, strategies, learning, learn_spp, iterations), ``folders``
      and ``masks``: whether it is an α map's (two strategies, the shown M, α₀ = 0.5);
    - ``convergence``: the convergence figure's renders at its largest K, by α₀, on the
      seeds every α₀ has: its configuration (at α₀ = 0.5) and ``folders: {α₀: [...]}``;
    - ``jobs``: the series folders (job outputs) of all of them.
    """
    budget = plan.budget
    figs = [f for f in plan.figures.values() if f.shows in FIGURE_TABLES + ("convergence",)]
    largest: dict[tuple[str, str], str] = {}
    for fig in figs:
        for scene, name in fig.rows():
            r = parse(name)
            if r.learning == "none":
                continue
            key = (scene, r.series)
            if key not in largest or parse(largest[key]).K < r.K:
                largest[key] = name
    renders, jobs = [], set()
    for (scene, _), name in largest.items():
        r = parse(name)
        seeds = plan.seeds(scene, name)
        renders.append({
            **_configuration(scene, name),
            "folders": [plan.render_folder(root, scene, s, name) for s in seeds],
            "masks": (r.strategies == 2 and r.M == shown_learn_spp(budget, scene)
                      and r.alpha0 == ALPHA_REF and r.spp is None and r.film is None),
        })
        jobs |= {plan.job_folder(root, scene, s, name) for s in seeds}
    conv = next(f for f in figs if f.kind == "convergence")
    scene = conv.scenes[0]
    names = [n for s, n in conv.rows() if parse(n).learning != "none"]
    K = max(parse(n).K for n in names)
    at_K = {parse(n).alpha0: n for n in names if parse(n).K == K}
    common = sorted(set.intersection(*(set(plan.seeds(scene, n)) for n in at_K.values())))
    convergence = {**_configuration(scene, at_K[ALPHA_REF]),
                   "folders": {a0: [plan.render_folder(root, scene, s, n) for s in common]
                               for a0, n in sorted(at_K.items())}}
    jobs |= {plan.job_folder(root, scene, s, n) for n in at_K.values() for s in common}
    return {"renders": renders, "convergence": convergence, "jobs": sorted(jobs)}


# ----------------------------------------------------------------------- reading a quantity

@dataclass(frozen=True)
class Reading:
    """A quantity's value and standard error (None: the table has no error for it) with
    its degrees of freedom (the seeds less one; inf for an error over many pixels), the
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
        ceiling = _kind_figure(cat, "learners").ceiling
        return [r for r in rows if r[Row.NAME] == ceiling[r[Row.SCENE]]]
    if q.table == "decomposition":   # the film study's renders of each scene
        films = _kind_figure(cat, "decomposition").films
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


def _held_out(q: Quantity, rows: list[dict], per_seed: Sequence[dict]) -> Reading:
    """A best without the winner's curse: the row chosen on the first seed alone (its
    per-seed value, from the validation table), its value reported on the other seeds
    (their mean ± standard error, with their count less one degrees of freedom). A timed
    ε_rel is each seed's per-sample one over the row's time ratio."""
    timed = q.key == TIMED_KEY
    base = PER_SAMPLE_KEY if timed else q.key
    if base not in (PER_SAMPLE_KEY, AT_STATED_N):
        raise ClaimError(f"a best reads ε_rel (timed, per sample or at the supplemental's N), not {q.key!r}")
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
    rest = [v for s, v in sorted(seeds[row[Row.SCENE], row[Row.NAME]].items()) if s != first]
    chosen = f"chosen on seed {first}, reported on {len(rest)} other seed{'s' * (len(rest) != 1)}"
    if not rest:
        return Reading(math.nan, math.nan, row, q.K, chosen=chosen + ": none left")
    mean = sum(rest) / len(rest)
    se = (math.sqrt(sum((v - mean) ** 2 for v in rest) / (len(rest) - 1) / len(rest))
          if len(rest) > 1 else math.nan)
    if timed:
        t, t_se = ratio(row), _number(row[Row.TIME_RATIO + Row.SE])
        mean, se = mean / t, mean / t * math.hypot(se / mean, t_se / t)
    return Reading(mean, se, row, q.K, df=len(rest) - 1, chosen=chosen)


def read(q: Quantity, tables: Mapping[str, list[dict]], settings: Settings, cat: Mapping, claim: str = "",
         shown_M: Mapping[str, int] | None = None) -> Reading:
    """Read a quantity from the tables ({stem: rows of read_table}, a best also the
    validation table's per-seed rows): ClaimError when its rows or its key are missing, or
    when it names more than one row without ``best``. ``shown_M``: per scene the M that
    an unnamed learned render has (the budget's shown M by default); ``cat``: the plan's
    figures."""
    budget = settings.budget
    shown_M = shown_M or {s: shown_learn_spp(budget, s) for s in settings.scenes}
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
    seeds = row.get(Row.SEEDS)
    df = math.inf if q.table == "quantities" or not seeds else seeds - 1
    return Reading(_number(row[q.key]), _number(row[se_key]) if se_key in row else None, row, q.K, df)


# ----------------------------------------------------------------------- the supplemental's values

def _printed_value(key: str, entry: dict, printed_ref: dict) -> float | None:
    """A printed column's value of a key: ε_rel as printed; per sample ε_rel·T/T_ref (its
    3–4 printed digits, where V_ref/V has 2); V as printed."""
    if key == TIMED_KEY:
        return entry["epsilon_rel"] / 100.0 if entry is not printed_ref else 1.0
    if key in (PER_SAMPLE_KEY, AT_STATED_N):
        return entry["epsilon_rel"] / 100.0 * entry["T"] / printed_ref["T"] if entry is not printed_ref else 1.0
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
    block = _printed_block(q.table, printed)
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


def paper_value(q: Quantity, printed: Mapping) -> float | None:
    """The supplemental's value of a quantity from the numbers Figs. 6–10 print (a curves
    table reads those of the scene's renders figure); None where it prints none."""
    entries = _printed_entries(q, printed)
    if not entries:
        return None
    values = [_printed_value(q.key, e, ref) for e, ref in entries]
    if None in values:
        return None
    if q.best is None and len(values) != 1:
        raise ClaimError(f"{q}: the supplemental prints {len(values)} values; take the best")
    return BEST[q.best](values) if q.best else values[0]


def supplemental_value(claim: Claim, printed: Mapping) -> float | None:
    """The supplemental's value of the row: of its quantity, or of the difference (the
    ratio, for ``reaches``) of its two."""
    left = claim.supplemental if claim.supplemental is not None else paper_value(claim.quantity, printed)
    if isinstance(claim.than, Quantity):
        right = paper_value(claim.than, printed)
        return None if left is None or right is None else left - right
    return left


def _printed_note(claim: Claim, printed: Mapping) -> list[str]:
    """Where the printed V and T of a column the row reads disagree with its printed ε_rel."""
    notes = []
    for q in (claim.quantity, claim.than):
        if not isinstance(q, Quantity) or q.best or q.key not in (TIMED_KEY, PER_SAMPLE_KEY):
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


def _unit(key: str) -> str:
    if key not in UNITS:
        raise ClaimError(f"no unit for the key {key!r}; the claims' units: {', '.join(sorted(UNITS))}")
    return UNITS[key]


def _format(value, unit: str, sign: bool = False) -> str:
    """A value in its unit: % and pp (of a fraction), g (3 digits), α (3 decimals)."""
    if missing(value):
        return "–"
    plus = "+" if sign else ""
    if unit in ("%", "pp"):
        return f"{100 * value:{plus}.1f} {unit}"
    return f"{value:{plus}.3g}" if unit in ("g", "×") else f"{value:{plus}.3f}"


def _format_se(se, unit: str) -> str:
    return f"{100 * se:.1f}" if unit in ("%", "pp") else f"{se:.2g}" if unit in ("g", "×") else f"{se:.3f}"


def _measured(x, se, unit) -> str:
    text = _format(x, unit, sign=unit == "pp")
    if missing(se) or text == "–":
        return text
    if unit in ("%", "pp"):
        return f"{text.removesuffix(' ' + unit)} ± {_format_se(se, unit)} {unit}"
    return f"{text} ± {_format_se(se, unit)}"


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
    pairs = [("N", budget["spp"], supplemental.N)] if on_renders else []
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
    return claim.rule, bound, bound, f"{what} {claim.rule} {_format(bound, unit)}, {band}"


def _combine(claim: Claim, left: Reading, right: Reading | None) -> tuple[float, float | None, float]:
    """(x, se, df) of a row: its quantity, or the difference (``reaches``: the ratio) of
    its two, with the smaller of their degrees of freedom."""
    if right is None:
        return left.value, left.se, left.df
    se = None if left.se is None or right.se is None else (left.se, right.se)
    df = min(left.df, right.df)
    if claim.rule == "reaches":
        x = left.value / right.value
        return x, None if se is None else x * math.hypot(se[0] / left.value, se[1] / right.value), df
    return left.value - right.value, None if se is None else math.hypot(*se), df


@dataclass(frozen=True)
class Decision:
    """A row's value, its error, degrees of freedom and verdict."""

    x: float
    se: float | None
    df: float
    verdict: str
    rule: str            # the rule in words (bounds)
    left: Reading
    right: Reading | None


def _decide(claim: Claim, tables: Mapping, settings: Settings, decision: dict, supplemental_: float | None,
            cat: Mapping, shown_M: Mapping | None = None) -> Decision:
    left = read(claim.quantity, tables, settings, cat, claim.claim, shown_M)
    right = read(claim.than, tables, settings, cat, claim.claim, shown_M) if isinstance(claim.than, Quantity) else None
    x, se, df = _combine(claim, left, right)
    unit = _row_unit(claim)
    kind, low, high, rule = bounds(claim, supplemental_, decision, unit)
    return Decision(x, se, df, verdict(kind, x, se, quantile(decision["false_alarm_rate"], df), low, high),
                    rule, left, right)


def _row_unit(claim: Claim) -> str:
    unit = _unit(claim.quantity.key)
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


def _in_study(claim: Claim, study: dict) -> bool:
    """Whether a study measures the row: untimed (a study's clock is not the run's), on its
    tables and scenes."""
    qs = [q for q in (claim.quantity, claim.than) if isinstance(q, Quantity)]
    return claim.version != "timed" and claim.status is None and all(
        q.table in study["tables"] and set(q.scenes) <= set(study["scenes"])
        and (study["names"] is None or q.name in study["names"]) for q in qs)


def decide(claim: Claim, tables: Mapping[str, list[dict]], settings: Settings, spec: dict, cat: Mapping,
           studies: Mapping[str, Mapping[str, list[dict]]] | None = None) -> dict:
    """The claims table's row of one claim (``cat``: the plan's figures; ``studies``:
    {study: its tables}, read for the claims of their scenes)."""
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
    if claim.status is not None:
        result = claim.status
        notes.insert(0, claim.why)
    extra = {}
    at_N = _at_stated_N(claim)
    if at_N is not None and claim.status is None:
        n = _decide(at_N, tables, settings, decision, supplemental_, cat)
        extra["at_stated_N"] = n
        notes.append(f"at N = {supplemental.N}, from this run's phases: {_measured(n.x, n.se, unit)} ({n.verdict})")
    for name, study in spec["studies"].items():
        if studies and _in_study(claim, study):
            shown = {s: study["shown_learn_spp"] for s in study["scenes"]} if study["shown_learn_spp"] else None
            sd = _decide(claim, studies[name], settings, decision, supplemental_, cat, shown)
            extra.setdefault("studies", {})[name] = sd
            notes.append(f"{study['what']} (the committed study {name}, {study['seeds']} "
                         f"seed{'s' * (study['seeds'] != 1)}): "
                         f"{_measured(sd.x, sd.se, unit)} ({sd.verdict})")
    return {"claim": claim.claim, "group": claim.group, "source": claim.source, "kind": _kind(claim),
            "supplemental": supplemental_, "reproduced": d.x, "se": d.se,
            "df": d.df if math.isfinite(d.df) else None, "rule": d.rule,
            "verdict": result, "note": "; ".join(notes), "figure": cat[claim.figure].stem, "unit": unit,
            "_claim": claim, "_extra": extra}


def _kind(claim: Claim) -> str:
    """What a row decides, for the headline: an ordering or a size, per sample or timed."""
    kind = "size" if claim.rule == "size" else "ordering"
    return f"{kind}, timed" if claim.version == "timed" else kind


def _reading_key(claim: Claim) -> tuple:
    """What a row measures: its quantities and, for a difference or ratio, how they combine."""
    return (claim.quantity, claim.than if isinstance(claim.than, Quantity) else None,
            claim.rule if claim.rule == "reaches" else None)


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
    if claim.version == "timed":
        twin = rows_by_claim.get(claim.claim.removesuffix(", timed") + ", per sample")
        if twin is not None and twin["verdict"] == REPRODUCED:
            return (f"the clock: per sample it reproduces (#{twin['id']}); the time ratios are this "
                    f"run's machine's, not the supplemental's GPUs")
        if twin is not None and twin["verdict"] == NOT_REPRODUCED:
            return f"as per sample (#{twin['id']}): the samples' variance, before any clock"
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
        if missing(value):
            return "–"
        se = row.get(f"{self.key}_se") if self.se else None
        return self.fmt(value) if missing(se) else f"{self.fmt(value)} ± {self.fmt(se)}"


class _Value(_Cell):
    """A number in the row's unit (CSV: exact)."""

    def cell(self, row: dict) -> str:
        return _format(row.get(self.key), row["unit"], sign=row["unit"] == "pp")


class _Measured(_Cell):
    """``reproduced`` ± ``se`` in the row's unit (CSV: the two and the unit)."""

    def keys(self) -> list[str]:
        return ["reproduced", "se", "unit"]

    def cell(self, row: dict) -> str:
        return _measured(row["reproduced"], row.get("se"), row["unit"])


class _Link(_Cell):
    """The id of the row whose measurement this one re-reads, as "#n"."""

    def cell(self, row: dict) -> str:
        return "–" if missing(row.get(self.key)) else f"#{int(row[self.key])}"


CLAIM_COLUMNS = (
    _Cell("id", "#"),
    _Cell("claim", "claim"),
    _Cell("group", "group"),
    _Cell("kind", "kind"),
    _Cell("source", "source"),
    _Value("supplemental", "supplemental"),
    _Measured("reproduced", "reproduced"),
    _Cell("rule", "rule"),
    _Cell("df", "df", lambda v: f"{v:g}"),
    _Cell("verdict", "verdict", lambda v: v if v == REPRODUCED else f"**{v}**"),
    _Link("same_as", "re-reads"),
    _Cell("cause", "cause"),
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


def rule_statement(spec: dict) -> str:
    """How a row is decided, in two sentences (the claims table's caption and the results page)."""
    d = spec["decision"]
    return (f"Each row is decided on its interval value ± q·SE, q the one-sided quantile of Student's t "
            f"at a false-alarm rate of {d['false_alarm_rate']:g} per bound with the SE's degrees of freedom "
            f"(the seeds less one; normal for an error over a mask's pixels), so that a true claim is "
            f"called not reproduced, or a false one reproduced, at most at that rate per bound: an ordering "
            f"holds when the interval lies past its bound, a size when it lies within ×÷{d['size_factor']:g} "
            f"of the supplemental's value (a wider, stated tolerance: the scenes are rebuilt and the "
            f"supplemental timed GPUs), a weight within {d['alpha']:g}, and the row is inconclusive where "
            f"the interval straddles a bound or has no error. A best (the captions' \"can achieve\") "
            f"reads only the supplemental's method, chooses its render on the first seed and reports it on "
            f"the others; the tally counts each distinct measurement once and leaves out the rows that are "
            f"not comparable, not applicable or true by construction.")


def assumptions(settings: Settings) -> str:
    """What the run assumes where the supplemental is silent: the paper budget's value
    (data/supplemental.yaml), this budget's where it has one, and why."""
    budget, paper = settings.budget, settings.budgets["paper"]
    parts = []
    for name, fact in supplemental.facts()["assumed"].items():
        value = (f"{paper[name]} in the paper budget, {budget[name]} in this one" if name in paper
                 else fact["value"])
        parts.append(f"{name.replace('_', ' ')}, {value} ({' '.join(fact['why'].split())})")
    return "Assumed where the supplemental is silent: " + "; ".join(parts) + "."


def caption(settings: Settings, spec: dict) -> str:
    """The claims table's caption: how the verdicts were reached."""
    return (f"The supplemental's claims decided on this run ({settings.budget_name} budget). Reproduced: "
            f"mean over the seeds ± its standard error, with its degrees of freedom (df). "
            f"{rule_statement(spec)} Each note says where the budget renders otherwise than the "
            f"supplemental states, and each not-reproduced row has its cause. {assumptions(settings)} "
            f"localbalance/data/claims.yaml says how each is read.")


def _rst(text: str) -> str:
    return re.sub(r"([\\`*|_])", r"\\\1", str(text))


def report_page(rows: Sequence[dict], settings: Settings, spec: dict) -> str:
    """The report's front-page table (reStructuredText): every claim, linked to its figure."""
    counts = tally(rows)
    lines = [f"{len(rows)} rows, {sum(counts.values())} distinct claims decided: "
             + ", ".join(f"{n} {v}" for v, n in counts.items()) + ".", "", _rst(caption(settings, spec)), "",
             ".. list-table::", "   :header-rows: 1", ""]
    lines += ["   * - " + "\n     - ".join(("#", "claim", "source", "supplemental", "reproduced", "rule",
                                             "verdict", "re-reads", "cause", "note"))]
    column = {c.key: c for c in CLAIM_COLUMNS}
    for r in rows:
        cells = [str(r["id"]), _rst(r["claim"]), f"{_rst(r['source'])} (`{r['figure']}.png`_)",
                 _rst(column["supplemental"].cell(r)), _rst(column["reproduced"].cell(r)),
                 _rst(r["rule"]), r["verdict"] if r["verdict"] == REPRODUCED else f"**{r['verdict']}**",
                 _rst(column["same_as"].cell(r)), _rst(r["cause"]) or "–", _rst(r["note"]) or "–"]
        lines.append("   * - " + "\n     - ".join(cells))
    return "\n".join(lines) + "\n"


def write_claims(config: Mapping, table_paths: Mapping[str, str | os.PathLike], stem: str | os.PathLike,
                 spec_path: str | os.PathLike | None = None,
                 study_paths: Mapping[str, Mapping[str, str | os.PathLike]] | None = None) -> list[dict]:
    """Decide every claim of the validated ``config`` on the tables ({stem: CSV path}, the validation table's among
    them) and the committed studies' ({study: {stem: CSV path}}, every study of the claims
    file; None: the claims without them); write ``stem``.csv, .md, .tex and the report's
    page ``stem``.rst."""
    spec = load(spec_path)
    studies = None if study_paths is None else {name: {s: read_table(p) for s, p in paths.items()}
                                                for name, paths in study_paths.items()}
    plan = build_plan(config)
    rows = evaluate(plan, {s: read_table(p) for s, p in table_paths.items()}, spec, studies)
    write_table(rows, CLAIM_COLUMNS, stem, caption(plan.settings, spec))
    write_text(f"{os.fspath(stem)}.rst", report_page(rows, plan.settings, spec))
    return rows
