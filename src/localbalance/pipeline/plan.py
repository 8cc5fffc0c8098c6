"""The jobs of a configuration: which renders each figure's renders need on which seeds,
which series render alone and which together (``localbalance batch``), their command
lines, what the timing stage times (in units, one job each, so that a figure times only
what it shows), the renders of the pictures on the budget's display lattice, and the
folders of them all. ``build_plan(config)`` makes it once per DAG (common.smk's PLAN).

``config`` is the validated pipeline configuration (settings.read_config); the figures
are the catalogue's (catalogue.figures), the budget's counts its ``Budget``.
"""

from __future__ import annotations

from functools import cached_property

from ..render_spec import RenderSpec
from .budget import Budget, lattice_pixels
from .catalogue import figures
from .names import RenderName, display_name, parse, with_learner
from .settings import Settings


def render_spec(series: str, iterations: dict[str, list[int]], budget: Budget) -> RenderSpec:
    """What one series (or reference) renders on ``budget``; ``iterations`` the plan's
    ``series_iterations`` (every K its figures ask of it)."""
    r = parse(series)
    N, film, stride = lattice(series, budget)
    counts = {"spp": N, "resolution": film, "stride": stride, "max_depth": budget.max_depth,
              "alpha0": r.alpha0 if r.strategies == 2 else None}
    if r.learning == "none":
        return RenderSpec(strategies=r.strategies, learning="none", **counts)
    ks = iterations.get(series)
    if ks is None:
        raise ValueError(f"no figure renders {series}")
    return RenderSpec(strategies=r.strategies, learning=r.learning, iterations=tuple(ks), learn_spp=r.M,
                      learner=r.learner, objective=r.objective, **counts)


def lattice(series: str, budget: Budget) -> tuple[int, tuple[int, int], int]:
    """N, the film (W, H) and the stride of a series' (or render's) renders on ``budget``."""
    r = parse(series)
    if r.film is None:
        return r.spp or budget.spp, budget.film, budget.stride
    return r.spp or budget.spp, (r.film, r.film), budget.film_stride(r.film)


def series_pixels(series: str, budget: Budget) -> int:
    """The pixels of the lattice a series renders on ``budget``."""
    _, film, stride = lattice(series, budget)
    return lattice_pixels(film, stride)


def traced(series: str, budget: Budget, ks: list[int]) -> int:
    """The samples one job of a series traces at each K of ``ks``: K·M learning samples per
    pixel for its largest K, and N − K·M for the render of each K, times the lattice's pixels."""
    N, M = lattice(series, budget)[0], parse(series).M or 0
    return (max(ks) * M + sum(N - k * M for k in ks)) * series_pixels(series, budget)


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
                for seed in self.budget.render_seeds(scene, name, fig.seeds):
                    seeds_of.setdefault((scene, name), set()).add(seed)
                    batch.setdefault((scene, seed, parse(name).series), set()).add(fig.batch)
        self._seeds = {key: sorted(v) for key, v in seeds_of.items()}
        self.renders: list[tuple[str, int, str]] = [(scene, seed, name) for (scene, name), v in self._seeds.items()
                                                    for seed in v]
        self._group = {key: next(iter(v)) if len(v) == 1 else None for key, v in batch.items()}

    def __repr__(self) -> str:
        """Its settings, so that Snakemake's params trigger sees a changed plan, and only that."""
        return f"Plan({self.settings!r})"

    def render(self, name: str) -> RenderName:
        """The render (or series) a name of the plan's means: what the claims and figures
        ask of a name, here rather than of the names' grammar."""
        return parse(name)

    def with_learner(self, name: str, learner: str) -> str:
        """A render's name with another learner (the same counts, weights and film)."""
        return with_learner(name, learner)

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

    def render_spec(self, series: str) -> RenderSpec:
        """What one series renders (``render_spec``)."""
        return render_spec(series, self.series_iterations, self.budget)

    def samples(self, series: str) -> int:
        """The samples one job of a series traces (``traced``)."""
        return traced(series, self.budget, self.series_iterations[series])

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
    def display(self):
        """The budget's display lattice (``Budget.display``), None where the pictures are
        drawn from the measurement's renders themselves (their first seed)."""
        return self.budget.display

    @property
    def display_seed(self) -> int:
        """The one seed of the pictures' renders: the first render seed."""
        return self.budget.seeds.render[0]

    @property
    def timing_seed(self) -> int:
        """The seed whose renders the timing stage times: the pictures' (``display_seed``)."""
        return self.display_seed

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

    @cached_property
    def display_budget(self) -> Budget:
        """The budget on the display's lattice and at its N."""
        return self.budget.on_lattice(self.display.stride, self.display.spp)

    def display_spec(self, series: str) -> RenderSpec:
        """What a display series renders: its measurement's configuration (M, K, mode,
        strategies, learner, objective, α₀, depth, film) on the display's stride, at the
        display's N."""
        return render_spec(display_name(series), self.display_iterations, self.display_budget)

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
        return traced(display_name(series), self.display_budget, self.display_iterations[series])



def build_plan(config: dict) -> Plan:
    """The plan of a schema-valid configuration, after the checks of every budget
    (Budget.check) and of the figures (catalogue.figures); ValueError naming the key. A
    DAG builds it once (workflow/rules/common.smk's PLAN) and hands it to the claims."""
    return Plan(Settings.of(config))
