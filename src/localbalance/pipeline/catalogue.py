"""What the pipeline renders and draws, as pure functions of the configuration.

- Render names: ``s{S}-none`` (a reference, equal weights) and
  ``s{S}-{mode}-M{M}-K{K}[-a{α₀}][-{learner}][-efficiency]`` (α₀ only when not 0.5, the
  learner only when not newton, the objective only when not variance). A learned render
  is one K of a *series*: one learning run ``s{S}-{mode}-M{M}[-a{α₀}][-{learner}][-efficiency]``
  renders every K that the figures ask of it from its weights (``render.run_series``),
  into ``<series folder>/K{K}``.
- Seeds: every reference, every render at a scene's shown M (α₀ = 0.5) and every render
  of the learners' figure has all of the budget's render seeds; the others have the first
  ``render_others`` of them.
- The figure catalogue: ``figures(config)``, name -> Figure.

``config`` is the validated pipeline configuration (config/config.yaml); a budget is
one entry of its ``budgets``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from ..defaults import check_budget as check_learning_budget
from ..defaults import check_weights
from ..learning.learners import LEARNERS
from ..vocabulary import OBJECTIVES, PAPER_LEARNER, PAPER_OBJECTIVE, reference_weights

ALPHA_REF = reference_weights(2)[1]
MODES = ("direct", "global")
NEWTON, VARIANCE = PAPER_LEARNER, PAPER_OBJECTIVE   # left out of the names
_LEARNER = "|".join(sorted((n for n in LEARNERS if n != NEWTON), key=len, reverse=True))
_SUFFIX = rf"(-a0\.[0-9]+)?(-({_LEARNER}))?(-{OBJECTIVES[1]})?"
RENDER_NAME = rf"s[23]-(none|(direct|global)-M[0-9]+-K[0-9]+{_SUFFIX})"
SERIES_NAME = rf"s[23]-(none|(direct|global)-M[0-9]+{_SUFFIX})"
_PARTS = re.compile(r"s(?P<S>[23])-(?P<learning>none|direct|global)"
                    r"(?:-M(?P<M>[0-9]+))?(?:-K(?P<K>[0-9]+))?(?:-a(?P<a0>0\.[0-9]+))?"
                    rf"(?:-(?P<learner>{_LEARNER}))?(?:-(?P<objective>{OBJECTIVES[1]}))?")


@dataclass(frozen=True)
class RenderName:
    """The parts of a render (or series) name."""

    strategies: int
    learning: str = "none"
    M: int | None = None
    K: int | None = None
    alpha0: float = ALPHA_REF
    learner: str = NEWTON
    objective: str = VARIANCE

    def __str__(self) -> str:
        if self.learning == "none":
            return f"s{self.strategies}-none"
        name = f"s{self.strategies}-{self.learning}-M{self.M}"
        name += "" if self.K is None else f"-K{self.K}"
        name += "" if self.alpha0 == ALPHA_REF else f"-a{self.alpha0:g}"
        name += "" if self.learner == NEWTON else f"-{self.learner}"
        return name + ("" if self.objective == VARIANCE else f"-{self.objective}")

    @property
    def series(self) -> str:
        """The series this render is one K of (a reference is its own series)."""
        return str(replace(self, K=None))

    @property
    def reference(self) -> str:
        """The reference of this render: equal weights of its strategy count."""
        return f"s{self.strategies}-none"


def parse(name: str) -> RenderName:
    """RenderName of a render or series name; ValueError naming the grammar otherwise."""
    m = _PARTS.fullmatch(name)
    if m is None or (m["learning"] == "none") != (m["M"] is None) or (
            m["learning"] == "none" and (m["K"] or m["learner"] or m["objective"])):
        raise ValueError(f"render name {name!r} does not match {RENDER_NAME} (or a series, {SERIES_NAME})")
    return RenderName(int(m["S"]), m["learning"], int(m["M"]) if m["M"] else None,
                      int(m["K"]) if m["K"] else None, float(m["a0"]) if m["a0"] else ALPHA_REF,
                      m["learner"] or NEWTON, m["objective"] or VARIANCE)


def render_name(strategies: int, learning: str = "none", M: int | None = None, K: int | None = None,
                alpha0: float = ALPHA_REF, learner: str = NEWTON, objective: str = VARIANCE) -> str:
    return str(RenderName(strategies, learning, M, K, alpha0, learner, objective))


def series_iterations(config: dict) -> dict[str, list[int]]:
    """Every K each series renders: those that the figures ask of it, in any scene."""
    out: dict[str, set[int]] = {}
    for _, _, name in renders(config):
        r = parse(name)
        out.setdefault(r.series, set()).add(r.K or 0)
    return {series: sorted(ks) for series, ks in out.items()}


def cli_arguments(series: str, iterations: dict[str, list[int]]) -> list[str]:
    """`localbalance render` arguments of one series (or reference), ``iterations`` the
    configuration's ``series_iterations`` (computed once for every job)."""
    r = parse(series)
    if r.learning == "none":
        args = ["--strategies", str(r.strategies), "--learning", "none"]
    else:
        ks = iterations.get(series)
        if ks is None:
            raise ValueError(f"no figure renders {series}")
        ks = ",".join(map(str, ks))
        args = ["--strategies", str(r.strategies), "--learning", r.learning,
                "--iterations", ks, "--learn-spp", str(r.M)]
        args += [] if r.learner == NEWTON else ["--learner", r.learner]
        args += [] if r.objective == VARIANCE else ["--objective", r.objective]
    if r.strategies == 2:
        args += ["--alpha0", f"{r.alpha0:g}"]
    return args


def check_budget(name: str, budget: dict) -> None:
    """ValueError naming the budget when one of its learning budgets M·K exceeds its N
    (render.Configuration's own check, for every render the budget asks for), or an α₀
    lies outside the region."""
    comparison = budget["learner_comparison"]
    budgets = {"learn_spp, shown_learn_spp, iterations": (
                   max(budget["learn_spp"] + list(budget["shown_learn_spp"].values())),
                   max(budget["iterations"] + budget["shown_iterations"])),
               "learner_comparison": (max(comparison["learn_spp"]), max(comparison["iterations"])),
               "learner_comparison.ceiling": (comparison["ceiling"]["learn_spp"],
                                              comparison["ceiling"]["iterations"])}
    for keys, (M, K) in budgets.items():
        try:
            check_learning_budget(budget["spp"], M, K)
        except ValueError as e:
            raise ValueError(f"budgets.{name}: {e}; allowed: M*K <= spp (lower {keys}, "
                             f"or raise spp)") from None
    for alpha0 in budget.get("alpha0", ()):
        try:
            check_weights((1 - alpha0, alpha0))
        except ValueError as e:
            raise ValueError(f"budgets.{name}.alpha0: {alpha0:g}: {e}") from None


def shown_learn_spp(budget: dict, scene: str) -> int:
    """M of the figures that show renders (Figs. 6-12, 14): the budget's per-scene value."""
    return budget["shown_learn_spp"].get(scene, budget["shown_learn_spp"]["default"])


def seeds(budget: dict, scene: str, name: str, every_seed: bool = False) -> list[int]:
    """Render seeds of one render: all for references, the shown M (α₀ = 0.5) and where
    ``every_seed`` (a figure that compares all its renders over the seeds), else the first few."""
    r = parse(name)
    headline = every_seed or r.learning == "none" or (r.M == shown_learn_spp(budget, scene) and r.alpha0 == ALPHA_REF)
    every = budget["seeds"]["render"]
    return list(every) if headline else list(every[: budget["seeds"]["render_others"]])


@dataclass(frozen=True)
class Figure:
    """One figure: its file slug, the kind of drawing, its scenes and the renders it measures
    (per scene, references included, in drawing order); ``every_seed``: each of them on
    every seed of the budget."""

    name: str
    slug: str
    kind: str
    scenes: tuple[str, ...]
    renders: dict[str, list[str]] = field(default_factory=dict)
    every_seed: bool = False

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


def _curves(budget, scene, strategies=2):
    return [render_name(strategies, mode, M, K) for mode in MODES for M in budget["learn_spp"]
            for K in budget["iterations"]]


def _comparison(budget, scene, strategies=2, modes=MODES):
    M = shown_learn_spp(budget, scene)
    return [render_name(strategies, mode, M, K) for mode in modes for K in budget["shown_iterations"]]


def _learners(config, budget, scene):
    """The learners' figure of one scene: every learner at each M and K, the converged
    ceiling (Newton at a large M), and the efficiency objective of one learner."""
    comparison, counts = config["learner_comparison"], budget["learner_comparison"]
    S = config["scene_settings"][scene].get("learner_strategies", 2)
    names = [render_name(S, "global", M, K, learner=learner) for learner in comparison["learners"]
             for M in counts["learn_spp"] for K in counts["iterations"]]
    ceiling = counts["ceiling"]
    names.append(render_name(S, "global", ceiling["learn_spp"], ceiling["iterations"]))
    names += [render_name(S, "global", max(counts["learn_spp"]), K, learner=comparison["objective_learner"],
                          objective="efficiency") for K in counts["iterations"]]
    return names


def figures(config: dict) -> dict[str, Figure]:
    """Every figure of the configured scenes, by name (fig01 ...), in name order.

    The numbers are the supplemental's; fig11 to fig15 go beyond it (convergence video,
    per-pixel efficiency maps, the bathroom's curves, the variance decomposition, the
    learners). Each
    scene's entry in ``scene_settings`` names its curves, renders and three-strategy
    figures.
    """
    budget = config["budgets"][config["budget"]]
    scenes = tuple(config["scenes"])
    settings = config["scene_settings"]
    unknown = [s for s in scenes if s not in settings]
    if unknown:
        raise ValueError(f"config scenes: {unknown} have no entry in scene_settings; "
                         f"allowed: {sorted(settings)}")
    if config["convergence_scene"] not in scenes:
        raise ValueError(f"config convergence_scene: {config['convergence_scene']!r} is not rendered; "
                         f"allowed: one of scenes {list(scenes)}")
    cat = {"fig01": Figure("fig01", "scenes", "scenes", scenes),
           "fig05": Figure("fig05", "colormap", "colormap", ())}
    for scene in scenes:
        slug = scene.replace("-", "_")
        entry = settings[scene]
        for key, kind, name, renders in (
                ("curves", "curves", f"efficiency_{slug}", _curves(budget, scene)),
                ("renders", "comparison", f"renders_{slug}", _comparison(budget, scene)),
                ("three_strategies", "comparison", f"{slug}_three_strategies",
                 _comparison(budget, scene, 3, ("global",)))):
            if entry.get(key):
                fig = entry[key]
                if fig in cat:
                    raise ValueError(f"config scene_settings.{scene}.{key}: {fig} is taken by "
                                     f"{cat[fig].slug}; allowed: a figure name no other entry uses")
                cat[fig] = Figure(fig, name, kind, (scene,), {scene: renders})
    scene = config["convergence_scene"]
    M = shown_learn_spp(budget, scene)
    cat["fig11"] = Figure("fig11", "convergence", "convergence", (scene,), {scene: [
        render_name(2, "global", M, K, a0) for a0 in budget["alpha0"] for K in budget["iterations"]]})
    K = max(budget["shown_iterations"])
    cat["fig12"] = Figure("fig12", "efficiency_maps", "maps", scenes, {
        s: [render_name(2, mode, shown_learn_spp(budget, s), K) for mode in MODES] for s in scenes})
    cat["fig14"] = Figure("fig14", "variance_decomposition", "decomposition", scenes,
                          {s: _comparison(budget, s) for s in scenes})
    comparison = config["learner_comparison"]
    for name in comparison["learners"] + [comparison["objective_learner"]]:
        if name not in LEARNERS:
            raise ValueError(f"config learner_comparison: unknown learner {name!r}; allowed: {', '.join(LEARNERS)}")
    fig = comparison["figure"]
    if fig in cat:
        raise ValueError(f"config learner_comparison.figure: {fig} is taken by {cat[fig].slug}; "
                         f"allowed: a figure name no other entry uses")
    cat[fig] = Figure(fig, "learners", "learners", scenes,
                      {s: _learners(config, budget, s) for s in scenes}, every_seed=True)
    return dict(sorted(cat.items()))


def renders(config: dict) -> list[tuple[str, int, str]]:
    """Every (scene, seed, render name) the figures measure, once each, in first-seen order."""
    budget = config["budgets"][config["budget"]]
    seen = {}
    for fig in figures(config).values():
        for scene, name in fig.rows():
            for seed in seeds(budget, scene, name, fig.every_seed):
                seen.setdefault((scene, seed, name), None)
    return list(seen)


def series(config: dict) -> list[tuple[str, int, str]]:
    """Every (scene, seed, series) job, once each."""
    return list(dict.fromkeys((scene, seed, parse(name).series) for scene, seed, name in renders(config)))


def series_folder(root: str, scene: str, seed: int, name: str) -> str:
    """The folder of the series job that renders ``name`` (a render or series name)."""
    return f"{root}/renders/{scene}/seed{seed}/{parse(name).series}"


def render_folder(root: str, scene: str, seed: int, name: str) -> str:
    """The folder of one render: a reference's series folder, or K{K} inside its series'."""
    r = parse(name)
    folder = series_folder(root, scene, seed, name)
    return folder if r.learning == "none" else f"{folder}/K{r.K}"
