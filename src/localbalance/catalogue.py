"""What the pipeline renders and draws, as pure functions of the configuration.

- Render names: ``s{S}-none`` (a reference, equal weights) and ``s{S}-{mode}-M{M}-K{K}[-a{α₀}]``
  (α₀ only when not 0.5). A learned render is one K of a *series*: one learning run
  ``s{S}-{mode}-M{M}[-a{α₀}]`` renders every K of the budget from its weights
  (``render.run_series``), into ``<series folder>/K{K}``.
- Seeds: every reference and every render at a scene's shown M (α₀ = 0.5) has all of the
  budget's render seeds; the others have the first ``render_others`` of them.
- The figure catalogue: ``figures(config)``, name -> Figure.

``config`` is the validated pipeline configuration (config/config.yaml); a budget is
one entry of its ``budgets``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from .learning import check_budget as check_learning_budget
from .learning import check_weights, reference_weights

ALPHA_REF = reference_weights(2)[1]
MODES = ("direct", "global")
RENDER_NAME = r"s[23]-(none|(direct|global)-M[0-9]+-K[0-9]+(-a0\.[0-9]+)?)"
SERIES_NAME = r"s[23]-(none|(direct|global)-M[0-9]+(-a0\.[0-9]+)?)"
_PARTS = re.compile(r"s(?P<S>[23])-(?P<learning>none|direct|global)"
                    r"(?:-M(?P<M>[0-9]+))?(?:-K(?P<K>[0-9]+))?(?:-a(?P<a0>0\.[0-9]+))?")


@dataclass(frozen=True)
class RenderName:
    """The parts of a render (or series) name."""

    strategies: int
    learning: str = "none"
    M: int | None = None
    K: int | None = None
    alpha0: float = ALPHA_REF

    def __str__(self) -> str:
        if self.learning == "none":
            return f"s{self.strategies}-none"
        name = f"s{self.strategies}-{self.learning}-M{self.M}"
        name += "" if self.K is None else f"-K{self.K}"
        return name + ("" if self.alpha0 == ALPHA_REF else f"-a{self.alpha0:g}")

    @property
    def series(self) -> str:
        """The series this render is one K of (a reference is its own series)."""
        return str(RenderName(self.strategies, self.learning, self.M, None, self.alpha0))

    @property
    def reference(self) -> str:
        """The reference of this render: equal weights of its strategy count."""
        return f"s{self.strategies}-none"


def parse(name: str) -> RenderName:
    """RenderName of a render or series name; ValueError naming the grammar otherwise."""
    m = _PARTS.fullmatch(name)
    if m is None or (m["learning"] == "none") != (m["M"] is None) or (m["learning"] == "none" and m["K"]):
        raise ValueError(f"render name {name!r} does not match {RENDER_NAME} (or a series, {SERIES_NAME})")
    return RenderName(int(m["S"]), m["learning"], int(m["M"]) if m["M"] else None,
                      int(m["K"]) if m["K"] else None, float(m["a0"]) if m["a0"] else ALPHA_REF)


def render_name(strategies: int, learning: str = "none", M: int | None = None, K: int | None = None,
                alpha0: float = ALPHA_REF) -> str:
    return str(RenderName(strategies, learning, M, K, alpha0))


def series_iterations(budget: dict) -> list[int]:
    """Every K a series renders: those of the curves and those shown."""
    return sorted(set(budget["iterations"]) | set(budget["shown_iterations"]))


def cli_arguments(series: str, budget: dict) -> list[str]:
    """`localbalance render` arguments of one series (or reference) under a budget."""
    r = parse(series)
    if r.learning == "none":
        args = ["--strategies", str(r.strategies), "--learning", "none"]
    else:
        ks = ",".join(map(str, series_iterations(budget)))
        args = ["--strategies", str(r.strategies), "--learning", r.learning,
                "--iterations", ks, "--learn-spp", str(r.M)]
    if r.strategies == 2:
        args += ["--alpha0", f"{r.alpha0:g}"]
    return args


def check_budget(name: str, budget: dict) -> None:
    """ValueError naming the budget when its largest M·K exceeds its N (render.Configuration's
    own check, for every render the budget asks for), or an α₀ lies outside the region."""
    M = max(budget["learn_spp"] + list(budget["shown_learn_spp"].values()))
    try:
        check_learning_budget(budget["spp"], M, max(series_iterations(budget)))
    except ValueError as e:
        raise ValueError(f"budgets.{name}: {e}; allowed: M*K <= spp (lower learn_spp, "
                         f"shown_learn_spp or iterations, or raise spp)") from None
    for alpha0 in budget.get("alpha0", ()):
        try:
            check_weights((1 - alpha0, alpha0))
        except ValueError as e:
            raise ValueError(f"budgets.{name}.alpha0: {alpha0:g}: {e}") from None


def shown_learn_spp(budget: dict, scene: str) -> int:
    """M of the figures that show renders (Figs. 6-12, 14): the budget's per-scene value."""
    return budget["shown_learn_spp"].get(scene, budget["shown_learn_spp"]["default"])


def seeds(budget: dict, scene: str, name: str) -> list[int]:
    """Render seeds of one render: all for references and the shown M, else the first few."""
    r = parse(name)
    headline = r.learning == "none" or (r.M == shown_learn_spp(budget, scene) and r.alpha0 == ALPHA_REF)
    every = budget["seeds"]["render"]
    return list(every) if headline else list(every[: budget["seeds"]["render_others"]])


@dataclass(frozen=True)
class Figure:
    """One figure: its file slug, the kind of drawing, its scenes and the renders it measures
    (per scene, references included, in drawing order)."""

    name: str
    slug: str
    kind: str
    scenes: tuple[str, ...]
    renders: dict[str, list[str]] = field(default_factory=dict)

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


def figures(config: dict) -> dict[str, Figure]:
    """Every figure of the configured scenes, by name (fig01 ...), in name order.

    The numbers are the supplemental's; fig11 to fig14 go beyond it (convergence video,
    per-pixel efficiency maps, the bathroom's curves, the variance decomposition). Each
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
    return dict(sorted(cat.items()))


def renders(config: dict) -> list[tuple[str, int, str]]:
    """Every (scene, seed, render name) the figures measure, once each, in first-seen order."""
    budget = config["budgets"][config["budget"]]
    seen = {}
    for fig in figures(config).values():
        for scene, name in fig.rows():
            for seed in seeds(budget, scene, name):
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
