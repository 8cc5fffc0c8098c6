"""The claims file, data/claims.yaml: its names (the verdicts, tables, keys and units the
claims use), its loading, checked against its JSON schema data/claims.schema.yaml, and
its claims resolved for a configuration (``resolve``: one ``Claim`` per row of the
claims table).

Pure Python: the DAG is built without Mitsuba, Dr.Jit or the render folders.
"""

from __future__ import annotations

import functools
import itertools
import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from importlib.resources import files
from pathlib import Path

import jsonschema
import yaml

from .. import supplemental
from ..pipeline.catalogue import figure_of
from ..pipeline.plan import Plan
from ..pipeline.settings import Settings
from ..vocabulary import Row

DEFAULT_PATH = files("localbalance") / "data" / "claims.yaml"
SCHEMA_PATH = files("localbalance") / "data" / "claims.schema.yaml"
# The verdicts counted in the tally (the first two are "decided"), then those shown but not
# counted ("readings differ": the supplemental's own printed numbers give two verdicts)
DECIDED = ("reproduced", "not reproduced", "inconclusive")
UNDECIDED = ("not comparable", "not applicable", "by construction", "readings differ")
VERDICTS = DECIDED + UNDECIDED
REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = DECIDED
NOT_COMPARABLE, NOT_APPLICABLE, BY_CONSTRUCTION, READINGS_DIFFER = UNDECIDED
# The kinds of table a quantity reads (the schema's `table`, with `quantities`)
FIGURE_TABLES = ("curves", "renders", "three_strategies")   # what a figure of one scene shows
KIND_TABLES = ("learners", "control_variate", "decomposition")   # the one figure of that kind
OWN_GROUP = "The artifact's own claims"                      # claims of ours, not the supplemental's
LINKS = ("scenes", "convergence", "colormap")                # figure kinds a row may link to
BEST = {"max": max, "min": min}
EXTREMES = {"smallest": min, "largest": max}                 # a render's M or film, among its rows
# A claim on ε_rel is three rows, one per reading of the cost: per sample (the method, free
# of any clock), timed (this machine's clock; the supplemental's ε are timed) and by rays
# (the rays traced, a cost free of the machine). Every other claim reads per sample.
PER_SAMPLE_KEY, TIMED_KEY, RAYS_KEY = "epsilon_rel_per_sample", "epsilon_rel", "epsilon_rel_rays"
READINGS = PER_SAMPLE, TIMED, BY_RAYS = "per sample", "timed", "by rays"
VERSIONS = {TIMED_KEY: ((PER_SAMPLE, PER_SAMPLE_KEY), (TIMED, TIMED_KEY), (BY_RAYS, RAYS_KEY))}
AT_STATED_N = Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N         # per sample at the supplemental's N
RATIO_KEYS = {"epsilon_rel", "epsilon_rel_per_sample", AT_STATED_N, "epsilon_rel_weights", "epsilon_rel_rays",
              "direct_light_share", "direct_pixel_share"}
UNITS = {**{k: "%" for k in RATIO_KEYS}, "V": "g",
         **{k: "α" for k in ("alpha_unlit", "alpha_indirect", "alpha_direct", "clamp_distance_direct",
                             "alpha0_spread", "weight_min")}}


class ClaimError(ValueError):
    """claims.yaml or a table does not fit: the message names the claim and what is wrong."""


def unit_of(key: str) -> str:
    """The unit of a key's values (UNITS): ClaimError for a key the claims do not know."""
    if key not in UNITS:
        raise ClaimError(f"no unit for the key {key!r}; the claims' units: {', '.join(sorted(UNITS))}")
    return UNITS[key]


def package_path(relative: str) -> str:
    """A path of the package's data, relative to the working directory where the package
    lies in it (as Snakemake's inputs are), else absolute."""
    path = os.fspath(files("localbalance") / relative)
    return os.path.relpath(path) if not os.path.relpath(path).startswith("..") else path


# ----------------------------------------------------------------------- the claims file

@functools.cache
def schema() -> dict:
    """data/claims.schema.yaml, itself checked against its draft's meta-schema."""
    loaded = yaml.safe_load(SCHEMA_PATH.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(loaded)
    return loaded


@dataclass(frozen=True)
class Tolerances:
    """The verdicts' tolerances (claims.yaml's ``decision``, which says what each means)."""

    false_alarm_rate: float   # per bound
    size_factor: float        # a size's band, ×÷
    alpha: float              # a weight's band, ±
    rounding: float           # of a printed number
    reach: float              # of "reaches"


@dataclass(frozen=True)
class Study:
    """A committed study whose tables the claims of its scenes are also decided on."""

    name: str
    what: str                            # its change, as the notes say it
    folder: str                          # its tables and record, in the package
    scenes: tuple[str, ...]
    tables: tuple[str, ...]              # the kinds of table it has
    names: tuple[str, ...] | None        # the renders it has (None: every one)
    shown_learn_spp: int | None          # the M of its unnamed learned renders (None: the budget's)
    seeds: int


@dataclass(frozen=True)
class ClaimsSpec:
    """claims.yaml, checked and typed: the tolerances, the supplemental's printed numbers
    (Figs. 6–10's, by table kind and scene, as ``printed`` reads them), the studies and the
    claims' entries (as the file has them; ``resolve`` expands them into rows)."""

    decision: Tolerances
    printed: Mapping
    studies: Mapping[str, Study]
    claims: tuple[Mapping, ...]

    @classmethod
    def of(cls, raw: Mapping) -> ClaimsSpec:
        """A schema-valid claims file's content (``read``)."""
        studies = {name: Study(name, e["what"], e["folder"], tuple(e["scenes"]), tuple(e["tables"]),
                               None if e["names"] is None else tuple(e["names"]), e["shown_learn_spp"], e["seeds"])
                   for name, e in raw["studies"].items()}
        return cls(Tolerances(**raw["decision"]), raw["printed"], studies, tuple(raw["claims"]))


def read(path: str | os.PathLike | None = None) -> dict:
    """claims.yaml's content (the package's file by default), checked against its schema:
    ClaimError naming the entry, what is wrong and what is allowed (the file's first error)."""
    path = Path(path) if path is not None else DEFAULT_PATH
    raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    error = next(jsonschema.Draft202012Validator(schema()).iter_errors(raw), None)
    if error is not None:
        raise ClaimError(_message(error, raw, path))
    return raw


def load(path: str | os.PathLike | None = None) -> ClaimsSpec:
    """claims.yaml (the package's by default), checked (``read``) and typed."""
    return ClaimsSpec.of(read(path))


def _message(error: jsonschema.ValidationError, spec: dict, path: Path) -> str:
    """One line for a schema error: the claim or study it is in, where in it, and what the
    schema allows there (a rule's or a combination's branch says its own description)."""
    where = list(error.absolute_path)
    if len(where) >= 2 and where[0] == "claims" and isinstance(spec["claims"][where[1]], dict):
        label, where = f"claim {spec['claims'][where[1]].get('claim', '?')!r}", where[2:]
    elif len(where) >= 2 and where[0] == "studies":
        label, where = f"study {where[1]!r}", where[2:]
    else:
        label = str(path)
    field = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in where).lstrip(".")
    at = f"{field}: " if field else ""
    branch = _branch(error.absolute_schema_path)
    if branch is not None:
        return f"{label}: {at}{branch}"
    if error.validator == "required":
        missing = ", ".join(repr(k) for k in error.validator_value if k not in error.instance)
        return f"{label}: {at}needs {missing}"
    if error.validator == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        return f"{label}: {at}unknown keys {sorted(set(error.instance) - set(known))}; allowed: {known}"
    if error.validator in ("enum", "const"):
        allowed = ", ".join(map(str, error.validator_value if error.validator == "enum" else [error.validator_value]))
    else:
        allowed = error.schema.get("description", error.message)
    return f"{label}: {field} {error.instance!r}; allowed: {allowed}"


def _branch(schema_path) -> str | None:
    """The description of the branch (a ``then``, or a schema holding a ``not``) that a
    schema path runs through, None where it runs through none."""
    root = node = schema()
    for key in schema_path:
        if isinstance(node, dict) and key not in node and "$ref" in node:   # the path omits a $ref
            node = root["$defs"][node["$ref"].removeprefix("#/$defs/")]
        if key == "not":
            return node["description"]
        node = node[key]
        if key == "then" and "description" in node:
            return node["description"]
    return None


@dataclass(frozen=True)
class Quantity:
    """What one side of a claim reads: ``key`` of the rows of ``table`` (of each of
    ``scenes``) that match the render; with ``best`` the best of them. A render left
    unnamed is of the supplemental's method (Newton on V from α₀ = 0.5) unless
    ``learner`` or ``objective`` say otherwise, at the scene's shown M unless ``M`` says
    otherwise (any M for a best); ``film`` picks a film-study render, ``ceiling`` the
    learners' figure's converged ceiling (with ``learner``, its counts with that learner),
    which no other quantity reads."""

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
    version: str = ""                     # one of READINGS, for ε_rel
    status: str | None = None             # NOT_COMPARABLE or BY_CONSTRUCTION, with its reason
    why: str = ""
    premise: str | None = None            # the claim (its row's words) this one rests on

    @property
    def reading(self) -> str:
        """How the row's cost is read: its version for ε_rel, else per sample (no clock)."""
        return self.version or PER_SAMPLE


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


def kind_figure(catalogue: Mapping, kind: str):
    """The catalogue's one figure of a kind that shows every scene or one (the learners',
    the film study's, a linked one): plan.figure_of, the configuration having at most one."""
    fig = figure_of(catalogue, kind)
    if fig is None:
        raise ClaimError(f"the catalogue has no {kind} figure; the claims read one")
    return fig


def _has_table(table: str, scene: str, catalogue: Mapping) -> bool:
    """Whether the catalogue has the table of ``scene`` (the quantities' one: every scene)."""
    if table == "quantities":
        return True
    if table in KIND_TABLES:
        fig = kind_figure(catalogue, table)
        return scene in (fig.films if table == "decomposition" else fig.renders)
    return figure_of(catalogue, table, scene) is not None


def _scenes(settings: Settings, table: str, scene, catalogue: Mapping, exclude=()) -> tuple[str, ...]:
    """The configured scenes a quantity reads: "*" every one that has the table, else the named one."""
    if scene == "*":
        return tuple(s for s in settings.scenes
                     if _has_table(table, s, catalogue) and s not in exclude)
    return (scene,)


def _quantity(settings: Settings, q: dict, catalogue: Mapping) -> Quantity:
    render = q["render"]
    strategies = render.get("strategies", 3 if q["table"] == "three_strategies" else 2)
    return Quantity(table=q["table"], scenes=_scenes(settings, q["table"], q["scene"], catalogue, q.get("exclude", ())),
                    key=q["key"], learning=render.get("learning"), K=int(render["K"]) if "K" in render else None,
                    name=render.get("name"),
                    strategies=tuple(strategies) if isinstance(strategies, list) else (int(strategies),),
                    best=q.get("best"), M=render.get("M"), learner=render.get("learner"),
                    objective=render.get("objective"), film=render.get("film"),
                    ceiling=bool(render.get("ceiling", False)))


def _needs(entry: dict) -> set[str]:
    """The tables of a scene that an entry reads or links to (a scene without one has no instance)."""
    needs = {q["table"] for q in (entry["quantity"], entry.get("than")) if isinstance(q, dict)}
    return needs | ({"renders"} if entry.get("figure") == "renders" else set())


def _each(settings: Settings, entry: dict, printed: Mapping, catalogue: Mapping) -> list[dict]:
    """The placeholder values of every instance of an entry, in the order of its ``each``.
    A size claim applies only to the scenes whose value the supplemental gives: a scene of
    one's own gets the orderings, never a size."""
    axes = dict(entry.get("each", {}))
    if "scene" in axes:
        scenes = axes["scene"]
        if scenes == "*":
            scenes = settings.scenes
        elif scenes == "convergence":
            scenes = list(figure_of(catalogue, "convergence").scenes)
        given = entry.get("supplemental")
        stated = set(supplemental.stated("scenes"))
        # the configured scenes, and only where they have what the entry reads
        axes["scene"] = [s for s in scenes if s in settings.scenes
                         and all(_has_table(t, s, catalogue) for t in _needs(entry))
                         and (entry["rule"] != "size" or s in stated
                              and (s in given if isinstance(given, dict) else s in printed_block(entry["quantity"]["table"], printed)))]
    return [dict(zip(axes, combo)) for combo in itertools.product(*axes.values())]


def printed_block(table: str, printed: Mapping) -> Mapping:
    """The printed numbers of a table's kind: Fig. 10's for three strategies, else Figs. 6–9's."""
    return printed["three_strategies" if table == "three_strategies" else "renders"]


def figure_name(catalogue: Mapping, table: str, scene: str) -> str:
    """The catalogue's figure of a scene's table kind (curves, renders, three_strategies,
    or the one figure of a kind: learners, decomposition)."""
    if table in KIND_TABLES:
        return kind_figure(catalogue, table).name
    fig = figure_of(catalogue, table, scene)
    if fig is None:
        raise ClaimError(f"scene {scene} has no {table} figure in config figures")
    return fig.name


def _link(catalogue: Mapping, entry: dict, q: Quantity) -> str:
    """The name of the figure a claim's row links to."""
    role = entry.get("figure")
    if role in LINKS:
        return kind_figure(catalogue, role).name
    return figure_name(catalogue, role or q.table, q.scenes[0])


def paper_figure(name: str) -> str:
    """"Fig. 6" of the catalogue's fig06 (the catalogue numbers the supplemental's figures so)."""
    return f"Fig. {int(name[3:])}"


def resolve(plan: Plan, spec: ClaimsSpec | None = None) -> list[Claim]:
    """Every claim of the plan's scenes, in the file's order: ``each`` expanded, ε_rel
    claims split into a row per reading (VERSIONS; a given value is the supplemental's
    timed one, which the by-rays row reads too), an instance beyond the scenes it is
    ``stated_for`` made one of the artifact's own."""
    spec = spec if spec is not None else load()
    settings, catalogue = plan.settings, plan.figures
    out = []
    for entry in spec.claims:
        for values in _each(settings, entry, spec.printed, catalogue):
            e = _fill(entry, values)
            q = _quantity(settings, e["quantity"], catalogue)
            if not q.scenes:
                continue
            than = _quantity(settings, e["than"], catalogue) if isinstance(e.get("than"), dict) else e.get("than")
            figure = _link(catalogue, e, q)
            given = e.get("supplemental")
            if isinstance(given, dict):
                given = given[values["scene"]]
            said = "–" if given is None else (f"{100 * given:g} %" if unit_of(q.key) == "%" else f"{given:g}")
            text = e["claim"].format_map(_Keep(supplemental=said))
            source = e["source"].format_map(_Keep(figure=paper_figure(figure)))
            status = NOT_COMPARABLE if "not_comparable" in e else BY_CONSTRUCTION if "by_construction" in e else None
            group = e["group"]
            stated = e.get("stated_for")
            if stated is not None and values.get("scene") not in stated:   # the claim carried beyond its scenes
                group, source = OWN_GROUP, f"{source}, stated for {', '.join(stated)}: ours on this scene"
            base = Claim(text, group, source, e["rule"], q, figure, than, e.get("value"), given,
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
                                   supplemental=given if version != PER_SAMPLE else None))
    names = [c.claim for c in out]
    if len(set(names)) != len(names):
        raise ClaimError(f"claims repeat: {sorted({n for n in names if names.count(n) > 1})}")
    return out
