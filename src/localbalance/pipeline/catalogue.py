"""The figure catalogue: what each configured figure shows, measures, times and draws
(``figures(settings)``, name -> Figure), built from ``SHOWS``, one builder per kind of
figure. Renders are named by ``names`` (its grammar); the seeds a render has are its
budget's (``Budget.render_seeds``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from ..learning.learners import CONTROL_VARIATE, LEARNERS
from ..vocabulary import LEARNED_MODES, OBJECTIVES
from .budget import Budget
from .names import NEWTON, parse, render_name
from .settings import Settings

# Folders of batched series: renders/{scene}/seed{seed}/{group}/{series}; never a series name
BATCH_GROUPS = ("learners", "films")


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

    ``seeds``: each render on that many of the budget's seeds (None: as ``Budget.render_seeds`` says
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


def _curves(budget: Budget, strategies: int = 2) -> list[str]:
    """Both learning modes at each of the curves' M and K."""
    return [render_name(strategies, mode, M, K) for mode in LEARNED_MODES for M in budget.learn_spp
            for K in budget.iterations]


def _comparison(budget: Budget, scene: str, strategies: int = 2, modes=LEARNED_MODES) -> list[str]:
    """``modes`` at the scene's shown M and each shown K."""
    M = budget.shown_M(scene)
    return [render_name(strategies, mode, M, K) for mode in modes for K in budget.shown_iterations]


def _films(budget: Budget, scene: str) -> list[str]:
    """The film study of one scene: at each film, both learning modes at the shown M and
    the study's K, beside the reference of the same film and N (rows() adds it)."""
    study = budget.film_study
    M, N = budget.shown_M(scene), budget.name_spp(budget.film_spp)
    return [render_name(2, mode, M, study.iterations, spp=N, film=budget.film_part(F))
            for F in study.films for mode in LEARNED_MODES]


def _ceiling(budget: Budget, strategies: int, learner: str = NEWTON) -> str:
    """The converged ceiling's render (the budget's ``learner_comparison.ceiling`` counts,
    global learning), with ``learner``."""
    ceiling = budget.learner_comparison.ceiling
    return render_name(strategies, "global", ceiling.learn_spp, ceiling.iterations, learner=learner)


def _learners(settings: Settings, budget: Budget, scene: str):
    """The learners' figure of one scene: every learner at each M and K, the converged
    ceiling (Newton at a large M), the efficiency objective of one learner (its timed
    panel, with the variance objective of the same learner); and the ceiling's name."""
    counts = budget.learner_comparison
    S = settings.scene_settings[scene].learner_strategies
    K_max, M_timed = max(counts.iterations), max(counts.learn_spp)
    # Newton at the shown M is a series the other figures render on every seed at the
    # budget's N (the maps' with two strategies, the three-strategy figure's with three):
    # its weights do not depend on N, so the figure takes it from them
    shown = budget.shown_M(scene) if S == 2 or _figure_names(settings, "three_strategies", scene) else None

    def N(learner, M):
        return None if learner == NEWTON and M == shown else budget.learners_spp(M, K_max)

    names = [render_name(S, "global", M, K, learner=learner, spp=N(learner, M))
             for learner in settings.learners for M in counts.learn_spp for K in counts.iterations]
    top = _ceiling(budget, S)
    N_timed = budget.learners_spp(M_timed, K_max)
    timed = [render_name(S, "global", M_timed, K, learner=settings.objective_learner,
                         objective=objective, spp=N_timed) for objective in OBJECTIVES for K in counts.iterations]
    names = list(dict.fromkeys(names + [top] + timed))
    M_max = max(counts.learn_spp)
    maps = [render_name(S, "global", M_max, K_max, learner=learner, spp=N(learner, M_max))
            for learner in settings.learners]   # the weight maps: Newton's and the best other's
    return names, [render_name(S, spp=N_timed)] + timed, top, maps


def _control_variate(settings: Settings, budget: Budget, scene: str):
    """The control variate's figure of one scene: Newton's weights with and without it
    (``newton-cv`` and ``newton``, the same learning samples, so the same weights) at
    each of the learners' M and K and at the converged ceiling; timed, against their
    reference, at the largest M; and the ceiling's name."""
    counts = budget.learner_comparison
    S = settings.scene_settings[scene].learner_strategies
    K_max, M_max = max(counts.iterations), max(counts.learn_spp)
    pair = (NEWTON, CONTROL_VARIATE)
    names = [render_name(S, "global", M, K, learner=learner, spp=budget.learners_spp(M, K_max))
             for learner in pair for M in counts.learn_spp for K in counts.iterations]
    tops = [_ceiling(budget, S, learner) for learner in pair]
    N_timed = budget.learners_spp(M_max, K_max)
    timed = [render_name(S, spp=N_timed)] + [render_name(S, "global", M_max, K, learner=learner, spp=N_timed)
                                              for learner in pair for K in counts.iterations]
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
    catalogue = {}
    for name, entry in settings.figures.items():
        shows, scene = entry.shows, entry.scene
        if scene is not None and scene not in scenes:
            if shows == "convergence":
                raise ValueError(f"config figures.{name}: scene {scene!r} is not rendered; "
                                 f"allowed: one of scenes {list(scenes)}")
            continue
        catalogue[name] = SHOWS[shows].build(name, shows, scene, settings)
    return dict(sorted(catalogue.items()))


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
    M = budget.shown_M(scene)
    return Figure(name, shows, (scene,), {scene: [
        render_name(2, "global", M, K, a0) for a0 in budget.alpha0 for K in budget.iterations]})


def _maps(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """Both learning modes at the shown M and the largest shown K, drawn from the display."""
    budget, K = settings.budget, max(settings.budget.shown_iterations)
    maps = {s: [render_name(2, mode, budget.shown_M(s), K) for mode in LEARNED_MODES]
            for s in settings.scenes}
    return Figure(name, shows, settings.scenes, maps,
                  display={s: [render_name(2)] + names for s, names in maps.items()})


def _decomposition(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """The renders figures' renders, and the film study's of its scenes."""
    budget, scenes = settings.budget, settings.scenes
    films = {s: _films(budget, s) for s in settings.film_study_scenes if s in scenes}
    return Figure(name, shows, scenes,
                  {s: list(dict.fromkeys(_comparison(budget, s) + films.get(s, []))) for s in scenes},
                  seeds=budget.film_study.seeds, films=films, batch="films")


def _learners_figure(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """Every learner against Newton and the converged ceiling, per scene (``_learners``)."""
    learners = {s: _learners(settings, settings.budget, s) for s in settings.scenes}
    return Figure(name, shows, settings.scenes, {s: v[0] for s, v in learners.items()},
                  seeds=len(settings.budget.seeds.render), timed={s: v[1] for s, v in learners.items()},
                  ceiling={s: v[2] for s, v in learners.items()}, batch="learners",
                  display={s: v[3] for s, v in learners.items()})


def _control_variate_figure(name: str, shows: str, scene: None, settings: Settings) -> Figure:
    """Newton's weights with and without the control variate, per scene (``_control_variate``);
    its maps come from the measured renders themselves (their first seed)."""
    pairs = {s: _control_variate(settings, settings.budget, s) for s in settings.scenes}
    return Figure(name, shows, settings.scenes, {s: v[0] for s, v in pairs.items()},
                  seeds=len(settings.budget.seeds.render), timed={s: v[1] for s, v in pairs.items()},
                  ceiling={s: v[2] for s, v in pairs.items()}, batch="learners")


def _timed(name: str, shows: str, scene: str, renders: list[str], drawn: bool) -> Figure:
    """A figure of one scene that times every render it shows against their reference
    (and draws them, ``drawn``, from the display)."""
    timed = {scene: [parse(renders[0]).reference] + renders}
    return Figure(name, shows, (scene,), {scene: renders}, timed=timed, display=timed if drawn else {})


def _curves_figure(name: str, shows: str, scene: str, settings: Settings) -> Figure:
    return _timed(name, shows, scene, _curves(settings.budget), drawn=False)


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


def figure_of(catalogue: Mapping[str, Figure], shows: str, scene: str | None = None) -> Figure | None:
    """The figure of ``catalogue`` that shows ``shows``, of ``scene`` for a figure of one
    scene (the one convergence figure needs none); None when the configuration has none."""
    found = [f for f in catalogue.values()
             if f.shows == shows and (scene is None or shows not in ONE_SCENE or f.scenes == (scene,))]
    return found[0] if found else None

