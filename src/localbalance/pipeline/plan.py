"""What the pipeline renders, times and draws, as pure functions of the configuration.

- The settings: ``Settings.of(config)``, the validated configuration by name.
- Seeds: every reference, every render at a scene's shown M (α₀ = 0.5) and every render
  of the learners' figure has all of the budget's render seeds; the film study the first
  ``film_study.seeds``; the others the first ``render_others``.
- The figure catalogue: ``figures(settings)``, name -> Figure; ``build_plan(config)``
  checks the configuration and adds the jobs: which series render alone and which
  together (``localbalance batch``), what the timing stage times (in units, one job each,
  so that a figure times only what it shows), and the renders of the pictures on the
  budget's display lattice.

Renders are named by ``names`` (its grammar). ``config`` is the validated pipeline
configuration (config/config.yaml, the schema's defaults applied: what Snakemake's rules
see, and what ``read_config`` and ``validated`` give outside them); a budget is one entry
of its ``budgets``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import yaml

from ..defaults import check_learning_budget, check_max_rounds, check_stride, check_weights
from ..files.scenes import parse_resolution
from ..learning.learners import CONTROL_VARIATE, LEARNERS
from ..vocabulary import LEARNED_MODES, OBJECTIVES
from .names import ALPHA_REF, NEWTON, VARIANCE, display_name, parse, render_name

# the checkout's configuration and its schema (the workflow's files, not the package's data)
ROOT = Path(__file__).resolve().parents[3]
CONFIG = ROOT / "config" / "config.yaml"
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"

# Folders of batched series: renders/{scene}/seed{seed}/{group}/{series}; never a series name
BATCH_GROUPS = ("learners", "films")


# ----------------------------------------------------------------------- the budget

def _spp(budget: dict, N: int) -> int | None:
    """A name's N part: None where N is the budget's own."""
    return None if N == budget["spp"] else N


def _learners_spp(budget: dict, M: int, K: int) -> int | None:
    """A name's N part for a learners' series of ``M`` up to ``K`` iterations: ``M·K +
    render_spp`` where the budget's ``learner_comparison`` has a ``render_spp`` (the final
    render's samples at K, which measure the weights' V), else the budget's N."""
    R = budget["learner_comparison"].get("render_spp")
    return _spp(budget, budget["spp"] if R is None else M * K + R)


def _film(budget: dict, F: int) -> int | None:
    """A name's film part: None where an F² film at the film study's stride is the budget's own."""
    lattice = budget["film_study"]["lattice"]
    return None if parse_resolution(budget["resolution"]) == (F, F) and budget["stride"] == F // lattice else F


def check_budget(name: str, budget: dict) -> None:
    """ValueError naming the budget and the key when one of its learning budgets M·K
    exceeds its N (method.run.Configuration's own check, for every render the budget
    asks for), an α₀ lies outside the region, or a stride or film does not divide."""
    comparison, films = budget["learner_comparison"], budget["film_study"]
    M_learners, K_learners = max(comparison["learn_spp"]), max(comparison["iterations"])
    budgets = (  # (the key of N, N, M, K, the keys of M and K)
        ("spp", budget["spp"], max(budget["learn_spp"] + list(budget["shown_learn_spp"].values())),
         max(budget["iterations"] + budget["shown_iterations"]), "learn_spp, shown_learn_spp, iterations"),
        ("learner_comparison.render_spp" if "render_spp" in comparison else "spp",
         _learners_spp(budget, M_learners, K_learners) or budget["spp"], M_learners, K_learners,
         "learner_comparison"),
        ("spp", budget["spp"], comparison["ceiling"]["learn_spp"], comparison["ceiling"]["iterations"],
         "learner_comparison.ceiling"),
        ("film_study.spp", films.get("spp", budget["spp"]), max(budget["shown_learn_spp"].values()),
         films["iterations"], "shown_learn_spp, film_study.iterations"))
    if "display" in budget:   # the pictures' renders: the shown M and K, the learners' largest
        budgets += (("display.spp", budget["display"]["spp"], max(budget["shown_learn_spp"].values()),
                     max(budget["shown_iterations"]), "shown_learn_spp, shown_iterations"),
                    ("display.spp", budget["display"]["spp"], M_learners, K_learners, "learner_comparison"))
    for spp_key, N, M, K, keys in budgets:
        try:
            check_learning_budget(N, M, K)
        except ValueError as e:
            raise ValueError(f"budgets.{name}: {e}; allowed: M*K <= N (lower {keys}, "
                             f"or raise {spp_key})") from None
    for alpha0 in budget["alpha0"]:
        try:
            check_weights((1 - alpha0, alpha0))
        except ValueError as e:
            raise ValueError(f"budgets.{name}.alpha0: {alpha0:g}: {e}") from None
    for key, lattice in (("stride", budget), ("display.stride", budget.get("display"))):
        try:
            if lattice is not None:
                check_stride(lattice["stride"], parse_resolution(budget["resolution"]))
        except ValueError as e:
            raise ValueError(f"budgets.{name}.{key}: {e}; allowed: a divisor of the film's width and height") from None
    for F in films["films"]:
        if F % films["lattice"]:
            raise ValueError(f"budgets.{name}.film_study.films: {F} is not a multiple of the lattice "
                             f"{films['lattice']}; allowed: films of lattice x stride pixels")
    timing = budget["timing"]
    if "max_rounds" in timing:   # optional: rounds to a target (the schema asks for target_se with it)
        try:
            check_max_rounds(timing["max_rounds"], timing["rounds"])
        except ValueError as e:
            raise ValueError(f"budgets.{name}.timing.max_rounds: {e}") from None


def shown_learn_spp(budget: dict, scene: str) -> int:
    """M of the figures that show renders (all but the curves, learners, scenes and colour map): the
    budget's per-scene value."""
    return budget["shown_learn_spp"].get(scene, budget["shown_learn_spp"]["default"])


def cli_arguments(series: str, iterations: dict[str, list[int]], budget: dict) -> list[str]:
    """`localbalance render` arguments of one series (or reference), but the scene, --out,
    --seed, --variant and --threads; ``iterations`` the plan's ``series_iterations``."""
    r = parse(series)
    if r.learning == "none":
        args = ["--strategies", str(r.strategies), "--learning", "none"]
    else:
        ks = iterations.get(series)
        if ks is None:
            raise ValueError(f"no figure renders {series}")
        args = ["--strategies", str(r.strategies), "--learning", r.learning,
                "--iterations", ",".join(map(str, ks)), "--learn-spp", str(r.M)]
        args += [] if r.learner == NEWTON else ["--learner", r.learner]
        args += [] if r.objective == VARIANCE else ["--objective", r.objective]
    if r.strategies == 2:
        args += ["--alpha0", f"{r.alpha0:g}"]
    if r.film is None:
        resolution, stride = budget["resolution"], budget["stride"]
    else:
        resolution, stride = r.film, r.film // budget["film_study"]["lattice"]
    return args + ["--spp", str(r.spp or budget["spp"]), "--resolution", str(resolution),
                   "--stride", str(stride), "--max-depth", str(budget["max_depth"])]


def seeds(budget: dict, scene: str, name: str, count: int | None = None) -> list[int]:
    """The render seeds a figure asks of one of its renders: the first ``count`` (a figure
    that compares all its renders over that many seeds), else all for references and the
    shown M (α₀ = 0.5, the budget's N and film) and the first ``render_others`` for the rest."""
    every = budget["seeds"]["render"]
    if count is not None:
        return list(every[:count])
    r = parse(name)
    headline = r.spp is None and r.film is None and (
        r.learning == "none" or (r.M == shown_learn_spp(budget, scene) and r.alpha0 == ALPHA_REF))
    return list(every) if headline else list(every[: budget["seeds"]["render_others"]])


# ----------------------------------------------------------------------- the settings

@dataclass(frozen=True)
class SceneSettings:
    exposure: float            # stops of the figures' tone mapping
    learner_strategies: int    # strategy count of its renders in the learners' figure


@dataclass(frozen=True)
class FigureEntry:
    shows: str                 # one of SHOWS
    scene: str | None          # the scene of a figure of one scene (ONE_SCENE), else None


@dataclass(frozen=True)
class Settings:
    """A schema-valid configuration by name: what the plan, the rules and the claims read.
    ``of`` takes one that ``validated`` (or the workflow's validate) has filled with the
    schema's defaults, so no default is applied again here."""

    budget_name: str
    budgets: Mapping[str, dict]                # every budget's counts, by name
    scenes: tuple[str, ...]
    scene_settings: Mapping[str, SceneSettings]
    figures: Mapping[str, FigureEntry]
    learners: tuple[str, ...]                  # of the learners' figure
    objective_learner: str                     # whose two objectives it compares
    film_study_scenes: tuple[str, ...]
    variant: str
    render_threads: int | str                  # N, or "all"
    false_alarm_rate: float                    # of one render's z test against the ground truth

    @classmethod
    def of(cls, config: Mapping) -> Settings:
        return cls(config["budget"], config["budgets"], tuple(config["scenes"]),
                   {s: SceneSettings(e["exposure"], e["learner_strategies"])
                    for s, e in config["scene_settings"].items()},
                   {n: FigureEntry(e["shows"], e.get("scene")) for n, e in config["figures"].items()},
                   tuple(config["learner_comparison"]["learners"]), config["learner_comparison"]["objective_learner"],
                   tuple(config["film_study"]["scenes"]), config["variant"], config["render_threads"],
                   config["validation"]["false_alarm_rate"])

    @property
    def budget(self) -> dict:
        """The counts of the budget that runs."""
        return self.budgets[self.budget_name]


# ----------------------------------------------------------------------- the figures

@dataclass(frozen=True)
class Show:
    """What a figure of the configuration's ``figures`` can show (``SHOWS``, below): its kind
    of drawing (figures.kinds), the rest of its file names ({scene}: its scene's, with "_"
    for "-"), whether it is a figure of one scene, and what it measures, times and draws
    (``build(name, shows, scene, settings)``, its Figure)."""

    kind: str
    slug: str
    one_scene: bool
    build: Callable[..., Figure]


@dataclass(frozen=True)
class Figure:
    """One figure: its name (fig01 ...), what it shows (one of ``SHOWS``), its scenes and
    the renders it measures (per scene, references included, in drawing order).

    ``seeds``: each render on that many of the budget's seeds (None: as ``seeds()`` says
    by its name); ``timed``: per scene, the
    renders whose timed ε_rel it shows (the timing stage times them); ``ceiling``: per
    scene, the render of the converged ceiling (the learners' figure); ``films``: per
    scene, the renders of the film study, in film order (the decomposition figure); ``batch``: the
    group of ``localbalance batch`` its own renders (those no other figure shows) join;
    ``display``: per scene, the renders whose images or weight maps it draws, from the
    budget's display lattice (Plan.display_folder), its numbers staying the measurement's.
    """

    name: str
    shows: str
    scenes: tuple[str, ...]
    renders: dict[str, list[str]] = field(default_factory=dict)
    seeds: int | None = None
    timed: dict[str, list[str]] = field(default_factory=dict)
    ceiling: dict[str, str] = field(default_factory=dict)
    films: dict[str, list[str]] = field(default_factory=dict)
    batch: str | None = None
    display: dict[str, list[str]] = field(default_factory=dict)

    def __post_init__(self):
        if self.shows not in SHOWS:
            raise ValueError(f"figure {self.name}: shows {self.shows!r}; allowed: {', '.join(SHOWS)}")
        if self.batch is not None and self.batch not in BATCH_GROUPS:
            raise ValueError(f"figure {self.name}: batch {self.batch!r}; allowed: {', '.join(BATCH_GROUPS)}")

    @property
    def kind(self) -> str:
        """Its kind of drawing (figures.kinds.FIGURE_KINDS)."""
        return SHOWS[self.shows].kind

    @property
    def slug(self) -> str:
        """The rest of its file names."""
        show = SHOWS[self.shows]
        return show.slug.format(scene=self.scenes[0].replace("-", "_")) if show.one_scene else show.slug

    @property
    def stem(self) -> str:
        return f"{self.name}_{self.slug}"

    def rows(self) -> list[tuple[str, str]]:
        """(scene, render name) of every render measured, each scene's references first."""
        out = []
        for scene, names in self.renders.items():
            refs = list(dict.fromkeys(parse(n).reference for n in names))
            out += [(scene, n) for n in refs + [n for n in names if n not in refs]]
        return out


def _figure_names(settings: Settings, shows: str, scene: str | None = None) -> list[str]:
    """The names of the configured figures that show ``shows`` (of ``scene``, if given)."""
    return [name for name, entry in settings.figures.items()
            if entry.shows == shows and (scene is None or entry.scene == scene)]


def _curves(budget, scene, strategies=2):
    return [render_name(strategies, mode, M, K) for mode in LEARNED_MODES for M in budget["learn_spp"]
            for K in budget["iterations"]]


def _comparison(budget, scene, strategies=2, modes=LEARNED_MODES):
    M = shown_learn_spp(budget, scene)
    return [render_name(strategies, mode, M, K) for mode in modes for K in budget["shown_iterations"]]


def _films(budget, scene):
    """The film study of one scene: at each film, both learning modes at the shown M and
    the study's K, beside the reference of the same film and N (rows() adds it)."""
    study = budget["film_study"]
    M, N = shown_learn_spp(budget, scene), _spp(budget, study.get("spp", budget["spp"]))
    return [render_name(2, mode, M, study["iterations"], spp=N, film=_film(budget, F))
            for F in study["films"] for mode in LEARNED_MODES]


def _ceiling(budget: dict, strategies: int, learner: str = NEWTON) -> str:
    """The converged ceiling's render (the budget's ``learner_comparison.ceiling`` counts,
    global learning), with ``learner``."""
    ceiling = budget["learner_comparison"]["ceiling"]
    return render_name(strategies, "global", ceiling["learn_spp"], ceiling["iterations"], learner=learner)


def _learners(settings: Settings, budget: dict, scene: str):
    """The learners' figure of one scene: every learner at each M and K, the converged
    ceiling (Newton at a large M), the efficiency objective of one learner (its timed
    panel, with the variance objective of the same learner); and the ceiling's name."""
    counts = budget["learner_comparison"]
    S = settings.scene_settings[scene].learner_strategies
    K_max, M_timed = max(counts["iterations"]), max(counts["learn_spp"])
    # Newton at the shown M is a series the other figures render on every seed at the
    # budget's N (the maps' with two strategies, the three-strategy figure's with three):
    # its weights do not depend on N, so the figure takes it from them
    shown = shown_learn_spp(budget, scene) if S == 2 or _figure_names(settings, "three_strategies", scene) else None

    def N(learner, M):
        return None if learner == NEWTON and M == shown else _learners_spp(budget, M, K_max)

    names = [render_name(S, "global", M, K, learner=learner, spp=N(learner, M))
             for learner in settings.learners for M in counts["learn_spp"] for K in counts["iterations"]]
    top = _ceiling(budget, S)
    N_timed = _learners_spp(budget, M_timed, K_max)
    timed = [render_name(S, "global", M_timed, K, learner=settings.objective_learner,
                         objective=objective, spp=N_timed) for objective in OBJECTIVES for K in counts["iterations"]]
    names = list(dict.fromkeys(names + [top] + timed))
    M_max = max(counts["learn_spp"])
    maps = [render_name(S, "global", M_max, K_max, learner=learner, spp=N(learner, M_max))
            for learner in settings.learners]   # the weight maps: Newton's and the best other's
    return names, [render_name(S, spp=N_timed)] + timed, top, maps


def _control_variate(settings: Settings, budget: dict, scene: str):
    """The control variate's figure of one scene: Newton's weights with and without it
    (``newton-cv`` and ``newton``, the same learning samples, so the same weights) at
    each of the learners' M and K and at the converged ceiling; timed, against their
    reference, at the largest M; and the ceiling's name."""
    counts = budget["learner_comparison"]
    S = settings.scene_settings[scene].learner_strategies
    K_max, M_max = max(counts["iterations"]), max(counts["learn_spp"])
    pair = (NEWTON, CONTROL_VARIATE)
    names = [render_name(S, "global", M, K, learner=learner, spp=_learners_spp(budget, M, K_max))
             for learner in pair for M in counts["learn_spp"] for K in counts["iterations"]]
    tops = [_ceiling(budget, S, learner) for learner in pair]
    N_timed = _learners_spp(budget, M_max, K_max)
    timed = [render_name(S, spp=N_timed)] + [render_name(S, "global", M_max, K, learner=learner, spp=N_timed)
                                              for learner in pair for K in counts["iterations"]]
    return names + tops, timed, tops[0]


def _check_figures(settings: Settings) -> None:
    """ValueError naming the ``figures`` entry that has a scene where it shows every scene
    or none where it shows one, a scene without settings, or what another entry shows."""
    seen = {}
    for name, entry in settings.figures.items():
        shows, scene = entry.shows, entry.scene
        if (scene is None) == (shows in ONE_SCENE):
            raise ValueError(f"config figures.{name}: a {shows} figure " + (
                "names its scene; allowed: scene, one of scene_settings" if scene is None
                else f"shows every scene; allowed: no scene (it has {scene!r})"))
        if scene is not None and scene not in settings.scene_settings:
            raise ValueError(f"config figures.{name}: scene {scene!r} has no entry in scene_settings; "
                             f"allowed: {sorted(settings.scene_settings)}")
        key = (shows, scene) if shows != "convergence" else (shows, None)
        if key in seen:
            raise ValueError(f"config figures.{name}: {seen[key]} shows {shows}"
                             + ("" if key[1] is None else f" of {scene}") + " too; allowed: one such figure")
        seen[key] = name


def figures(settings: Settings) -> dict[str, Figure]:
    """Every figure of the configured scenes, by name (fig01 ...), in name order: the
    configuration's ``figures``, less those of a scene that is not rendered.

    The numbers are the supplemental's; fig11 to fig16 go beyond it (convergence video,
    per-pixel efficiency maps, the bathroom's curves, the variance decomposition and the
    film study, the learners, the control variate).
    """
    scenes = settings.scenes
    unknown = [s for s in scenes if s not in settings.scene_settings]
    if unknown:
        raise ValueError(f"config scenes: {unknown} have no entry in scene_settings; "
                         f"allowed: {sorted(settings.scene_settings)}")
    _check_figures(settings)
    for name in settings.learners + (settings.objective_learner,):
        if name not in LEARNERS:
            raise ValueError(f"config learner_comparison: unknown learner {name!r}; allowed: {', '.join(LEARNERS)}")
    cat = {}
    for name, entry in settings.figures.items():
        shows, scene = entry.shows, entry.scene
        if scene is not None and scene not in scenes:
            if shows == "convergence":
                raise ValueError(f"config figures.{name}: scene {scene!r} is not rendered; "
                                 f"allowed: one of scenes {list(scenes)}")
            continue
        cat[name] = SHOWS[shows].build(name, shows, scene, settings)
    return dict(sorted(cat.items()))


# ----------------------------------------------------------------------- what each figure shows

def _of_every_scene(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """A figure of every scene that measures no render (the scenes figure)."""
    return Figure(name, shows, settings.scenes)


def _of_no_scene(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """A figure of no scene (the colour map)."""
    return Figure(name, shows, ())


def _convergence(name: str, shows: str, scene: str, settings: Settings) -> Figure:
    """Global learning from every α₀ of the budget, at each of its K."""
    budget = settings.budget
    M = shown_learn_spp(budget, scene)
    return Figure(name, shows, (scene,), {scene: [
        render_name(2, "global", M, K, a0) for a0 in budget["alpha0"] for K in budget["iterations"]]})


def _maps(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """Both learning modes at the shown M and the largest shown K, drawn from the display."""
    budget, K = settings.budget, max(settings.budget["shown_iterations"])
    maps = {s: [render_name(2, mode, shown_learn_spp(budget, s), K) for mode in LEARNED_MODES]
            for s in settings.scenes}
    return Figure(name, shows, settings.scenes, maps,
                  display={s: [render_name(2)] + names for s, names in maps.items()})


def _decomposition(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """The renders figures' renders, and the film study's of its scenes."""
    budget, scenes = settings.budget, settings.scenes
    films = {s: _films(budget, s) for s in settings.film_study_scenes if s in scenes}
    return Figure(name, shows, scenes,
                  {s: list(dict.fromkeys(_comparison(budget, s) + films.get(s, []))) for s in scenes},
                  seeds=budget["film_study"]["seeds"], films=films, batch="films")


def _learners_figure(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """Every learner against Newton and the converged ceiling, per scene (``_learners``)."""
    learners = {s: _learners(settings, settings.budget, s) for s in settings.scenes}
    return Figure(name, shows, settings.scenes, {s: v[0] for s, v in learners.items()},
                  seeds=len(settings.budget["seeds"]["render"]), timed={s: v[1] for s, v in learners.items()},
                  ceiling={s: v[2] for s, v in learners.items()}, batch="learners",
                  display={s: v[3] for s, v in learners.items()})


def _control_variate_figure(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """Newton's weights with and without the control variate, per scene (``_control_variate``);
    its maps come from the measured renders themselves (their first seed)."""
    pairs = {s: _control_variate(settings, settings.budget, s) for s in settings.scenes}
    return Figure(name, shows, settings.scenes, {s: v[0] for s, v in pairs.items()},
                  seeds=len(settings.budget["seeds"]["render"]), timed={s: v[1] for s, v in pairs.items()},
                  ceiling={s: v[2] for s, v in pairs.items()}, batch="learners")


def _timed(name: str, shows: str, scene: str, renders: list[str], drawn: bool) -> Figure:
    """A figure of one scene that times every render it shows against their reference
    (and draws them, ``drawn``, from the display)."""
    timed = {scene: [parse(renders[0]).reference] + renders}
    return Figure(name, shows, (scene,), {scene: renders}, timed=timed, display=timed if drawn else {})


def _curves_figure(name: str, shows: str, scene: str, settings: Settings) -> Figure:
    return _timed(name, shows, scene, _curves(settings.budget, scene), drawn=False)


def _renders(name: str, shows: str, scene: str, settings: Settings) -> Figure:
    return _timed(name, shows, scene, _comparison(settings.budget, scene), drawn=True)


def _three_strategies(name: str, shows: str, scene: str, settings: Settings) -> Figure:
    return _timed(name, shows, scene, _comparison(settings.budget, scene, 3, ("global",)), drawn=True)


SHOWS = {
    "scenes": Show("scenes", "scenes", False, _of_every_scene),
    "curves": Show("curves", "efficiency_{scene}", True, _curves_figure),
    "colormap": Show("colormap", "colormap", False, _of_no_scene),
    "renders": Show("comparison", "renders_{scene}", True, _renders),
    "three_strategies": Show("comparison", "{scene}_three_strategies", True, _three_strategies),
    "convergence": Show("convergence", "convergence", True, _convergence),
    "maps": Show("maps", "efficiency_maps", False, _maps),
    "decomposition": Show("decomposition", "variance_decomposition", False, _decomposition),
    "learners": Show("learners", "learners", False, _learners_figure),
    "control_variate": Show("control_variate", "control_variate", False, _control_variate_figure),
}
ONE_SCENE = tuple(shows for shows, show in SHOWS.items() if show.one_scene)


def figure_of(figures_: Mapping[str, Figure], shows: str, scene: str | None = None) -> Figure | None:
    """The figure of ``figures_`` that shows ``shows``, of ``scene`` for a figure of one
    scene (the one convergence figure needs none); None when the configuration has none."""
    found = [f for f in figures_.values()
             if f.shows == shows and (scene is None or shows not in ONE_SCENE or f.scenes == (scene,))]
    return found[0] if found else None


# ----------------------------------------------------------------------- the jobs

class Plan:
    """The figures of a configuration and the jobs that make them, computed once.

    A series renders in its own job (``localbalance render``) unless every figure that
    shows it on a seed has the same ``batch`` group: then it renders with the group's
    other series of that scene and seed in one ``localbalance batch`` job, whose output
    folder renders/{scene}/seed{seed}/{group} holds their folders.
    """

    def __init__(self, settings: Settings):
        self.settings = settings
        self.budget = settings.budget
        self.figures = figures(settings)
        seeds_of: dict[tuple, set] = {}   # (scene, name) -> its seeds, over every figure
        batch: dict[tuple, set] = {}      # (scene, seed, series) -> the groups of its figures
        for fig in self.figures.values():
            for scene, name in fig.rows():
                for seed in seeds(self.budget, scene, name, fig.seeds):
                    seeds_of.setdefault((scene, name), set()).add(seed)
                    batch.setdefault((scene, seed, parse(name).series), set()).add(fig.batch)
        self._seeds = {key: sorted(v) for key, v in seeds_of.items()}
        self.renders: list[tuple[str, int, str]] = [(scene, seed, name) for (scene, name), v in self._seeds.items()
                                                    for seed in v]
        self._group = {key: next(iter(v)) if len(v) == 1 else None for key, v in batch.items()}

    def seeds(self, scene: str, name: str) -> list[int]:
        """Every seed of one render (as often as any figure asks for it)."""
        return self._seeds[scene, name]

    def equal_weights(self, scene: str, seed: int, name: str, fig: str | None = None) -> list[str]:
        """Every reference rendered on ``seed`` of ``scene`` with the strategy count and film
        of ``name`` (any N), of those figure ``fig`` measures (None: of every figure): the
        renders whose V is pooled for its weights' ε_rel. A figure pools only its own, so
        that its table needs no other figure's renders."""
        r = parse(name)
        pool = self._equal_weights[scene, seed, r.strategies, r.film]
        if fig is None:
            return pool
        own = {n for s, n in self.figures[fig].rows() if s == scene}
        return [n for n in pool if n in own]

    @cached_property
    def _equal_weights(self) -> dict[tuple, list[str]]:
        out: dict[tuple, list[str]] = {}
        for scene, seed, name in self.renders:
            r = parse(name)
            if r.learning == "none":
                out.setdefault((scene, seed, r.strategies, r.film), []).append(name)
        return out

    @cached_property
    def series_iterations(self) -> dict[str, list[int]]:
        """Every K each series renders: those that the figures ask of it, in any scene."""
        out: dict[str, set[int]] = {}
        for _, _, name in self.renders:
            r = parse(name)
            out.setdefault(r.series, set()).add(r.K or 0)
        return {series: sorted(ks) for series, ks in out.items()}

    def cli_arguments(self, series: str) -> list[str]:
        return cli_arguments(series, self.series_iterations, self.budget)

    def samples(self, series: str) -> int:
        """The samples one job of a series traces: K·M learning samples per pixel for its
        largest K, and N − K·M for the render of each K, times the lattice's pixels."""
        return self._samples(series, self.cli_arguments(series), self.series_iterations[series])

    @staticmethod
    def _samples(series: str, args: list[str], ks: list[int]) -> int:
        r = parse(series)
        N, stride = int(args[args.index("--spp") + 1]), int(args[args.index("--stride") + 1])
        w, h = parse_resolution(args[args.index("--resolution") + 1])
        per_pixel = max(ks) * (r.M or 0) + sum(N - k * (r.M or 0) for k in ks)
        return per_pixel * (w // stride) * (h // stride)

    @property
    def series(self) -> list[tuple[str, int, str]]:
        """Every (scene, seed, series), once each."""
        return list(self._group)

    @cached_property
    def jobs(self) -> list[tuple[str, int, str]]:
        """The (scene, seed, series) that render alone."""
        return [key for key, group in self._group.items() if group is None]

    @cached_property
    def batches(self) -> dict[tuple[str, int, str], list[str]]:
        """(scene, seed, group) -> the series that render together."""
        out: dict[tuple, list[str]] = {}
        for (scene, seed, series), group in self._group.items():
            if group is not None:
                out.setdefault((scene, seed, group), []).append(series)
        return out

    def _group_of(self, scene: str, seed: int, series: str) -> str | None:
        try:
            return self._group[scene, seed, series]
        except KeyError:
            raise ValueError(f"no figure renders {scene} {series} on seed {seed}") from None

    def job_folder(self, root: str, scene: str, seed: int, name: str) -> str:
        """The output folder of the job that renders ``name`` (a render or series name)."""
        series = parse(name).series
        return f"{root}/renders/{scene}/seed{seed}/{self._group_of(scene, seed, series) or series}"

    def series_folder(self, root: str, scene: str, seed: int, name: str) -> str:
        """The folder of the series that renders ``name``: its job's, or one in its batch's."""
        series = parse(name).series
        group = self._group_of(scene, seed, series)
        return f"{root}/renders/{scene}/seed{seed}/" + (f"{group}/{series}" if group else series)

    def render_folder(self, root: str, scene: str, seed: int, name: str) -> str:
        """The folder of one render: a reference's series folder, or K{K} inside its series'."""
        r = parse(name)
        folder = self.series_folder(root, scene, seed, name)
        return folder if r.learning == "none" else f"{folder}/K{r.K}"

    @cached_property
    def film_groundtruths(self) -> list[tuple[str, int]]:
        """(scene, film) of every ground truth on another film's lattice than the budget's:
        the film study's renders are validated on their own lattice."""
        return list(dict.fromkeys((scene, parse(name).film) for scene, _, name in self.renders
                                  if parse(name).film is not None))

    @cached_property
    def _timing_units(self) -> dict[tuple[str, str], tuple[list[str], tuple[str, ...]]]:
        """(scene, unit) -> (the renders timed, reference first; the figures that show them
        timed). A unit is the renders timed against one reference by the same figures, so
        that each render is timed once and a figure's timed rows are its units' alone."""
        figs_of: dict[tuple, list[str]] = {}   # (scene, name) -> the figures that time it
        for fig in self.figures.values():
            for scene, names in fig.timed.items():
                for name in names:
                    figs_of.setdefault((scene, name), []).append(fig.name)
        out: dict[tuple, tuple] = {}
        for (scene, name), figs in figs_of.items():
            reference = parse(name).reference
            if name != reference:
                unit = ".".join([reference, *figs])
                out.setdefault((scene, unit), ([reference], tuple(figs)))[0].append(name)
        return out

    @cached_property
    def timings(self) -> dict[tuple[str, str], list[str]]:
        """(scene, unit) -> the renders one timing job times against their reference (on
        the first seed), reference first; the unit's name is the reference's and its figures'."""
        return {key: names for key, (names, _) in self._timing_units.items()}

    def timing_units(self, fig: str) -> list[tuple[str, str]]:
        """The (scene, unit) of the timing jobs whose ratios figure ``fig`` shows."""
        return [key for key, (_, figs) in self._timing_units.items() if fig in figs]

    def timing_of(self, scene: str, name: str, fig: str) -> str | None:
        """The unit of ``fig``'s timing that times ``name`` (a reference: the first of its
        units that has it), or None where none does."""
        for s, unit in self.timing_units(fig):
            if s == scene and name in self.timings[s, unit]:
                return unit
        return None

    # ------------------------------------------------------------------- the display lattice

    @property
    def display(self) -> dict | None:
        """The budget's display lattice (``display``), None where the pictures are drawn from
        the measurement's renders themselves (their first seed)."""
        return self.budget.get("display")

    @property
    def display_seed(self) -> int:
        """The one seed of the pictures' renders: the first render seed."""
        return self.budget["seeds"]["render"][0]

    @cached_property
    def _display_groups(self) -> dict[tuple[str, str], str | None]:
        """(scene, display name) of every render a figure draws, with the reference of its
        strategy count (the name without its N part, as every display render has the
        display's N: ``display_name``) -> its series' batch group, as in the measurement: a
        series that only one group's figures draw renders in that group's batch."""
        groups: dict[tuple, set] = {}
        for fig in self.figures.values():
            for scene, names in fig.display.items():
                for name in map(display_name, names):
                    for n in (parse(name).reference, name):
                        groups.setdefault((scene, n), set()).add(fig.batch)
        series: dict[tuple, set] = {}
        for (scene, name), g in groups.items():
            series.setdefault((scene, parse(name).series), set()).update(g)
        return {(scene, name): next(iter(g)) if len(g := series[scene, parse(name).series]) == 1 else None
                for scene, name in groups}

    @cached_property
    def _display_series_groups(self) -> dict[tuple[str, str], str | None]:
        return {(scene, parse(name).series): group for (scene, name), group in self._display_groups.items()}

    @property
    def display_renders(self) -> list[tuple[str, str]]:
        """(scene, display name) of every render a figure draws, each reference among them."""
        return list(self._display_groups)

    @cached_property
    def display_iterations(self) -> dict[str, list[int]]:
        """Every K each display series renders."""
        out: dict[str, set[int]] = {}
        for _, name in self.display_renders:
            r = parse(name)
            out.setdefault(r.series, set()).add(r.K or 0)
        return {series: sorted(ks) for series, ks in out.items()}

    @cached_property
    def display_jobs(self) -> list[tuple[str, str]]:
        """(scene, series) of the display series that render alone (none without a display)."""
        if self.display is None:
            return []
        return list(dict.fromkeys((scene, parse(name).series) for (scene, name), group
                                  in self._display_groups.items() if group is None))

    @cached_property
    def display_batches(self) -> dict[tuple[str, str], list[str]]:
        """(scene, group) -> the display series that render together."""
        out: dict[tuple, dict] = {}
        if self.display is not None:
            for (scene, name), group in self._display_groups.items():
                if group is not None:
                    out.setdefault((scene, group), {})[parse(name).series] = None
        return {key: list(v) for key, v in out.items()}

    def display_arguments(self, series: str) -> list[str]:
        """`localbalance render` arguments of a display series: its measurement's
        configuration (M, K, mode, strategies, learner, objective, α₀, depth, film) on the
        display's stride, at the display's N."""
        lattice = {**self.budget, "stride": self.display["stride"], "spp": self.display["spp"]}
        return cli_arguments(display_name(series), self.display_iterations, lattice)

    def display_job_folder(self, root: str, scene: str, name: str) -> str:
        """The output folder of the job that renders ``name`` (a measurement's or a display
        name) for the pictures: the measurement's first seed where there is no display."""
        if self.display is None:
            return self.job_folder(root, scene, self.display_seed, name)
        series = parse(display_name(name)).series
        group = self._display_series_groups[scene, series]
        return f"{root}/display/{scene}/seed{self.display_seed}/{group or series}"

    def display_folder(self, root: str, scene: str, name: str) -> str:
        """The folder of one render as the pictures show it."""
        if self.display is None:
            return self.render_folder(root, scene, self.display_seed, name)
        r = parse(display_name(name))
        group = self._display_series_groups[scene, r.series]
        folder = f"{root}/display/{scene}/seed{self.display_seed}/" + (f"{group}/{r.series}" if group else r.series)
        return folder if r.learning == "none" else f"{folder}/K{r.K}"

    def display_samples(self, series: str) -> int:
        """The samples one display job traces (as ``samples``)."""
        return self._samples(series, self.display_arguments(series), self.display_iterations[series])


def validated(config: dict) -> dict:
    """``config`` checked against the workflow's schema, which fills in its defaults, as
    common.smk's validate does; returned for chaining."""
    from snakemake.utils import validate   # the workflow's own check (a render job never needs it)

    validate(config, str(SCHEMA))
    return config


def read_config(path: str | Path = CONFIG) -> dict:
    """A configuration file as the workflow's rules see it (``validated``)."""
    return validated(yaml.safe_load(Path(path).read_text(encoding="utf-8")))


def build_plan(config: dict) -> Plan:
    """The plan of a schema-valid configuration, after the checks of every budget
    (check_budget) and of the figures (figures); ValueError naming the key. A DAG builds
    it once (workflow/rules/common.smk's PLAN) and hands it to the claims."""
    for name, budget in config["budgets"].items():
        try:
            check_budget(name, budget)
        except ValueError as e:
            raise ValueError(f"config {e}") from None
    return Plan(Settings.of(config))
