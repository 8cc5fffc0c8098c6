"""One budget of the configuration's ``budgets``: a run's sample counts, lattices, seeds
and clock, read from the schema-validated configuration and checked once (``Budget.of``),
so that the plan, the rules and the claims read typed fields and not nested keys.

The schema (workflow/schemas/config.schema.yaml) says what each field means and fills in
its defaults; an optional field absent there is None here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

from ..defaults import check_learning_budget, check_max_rounds, check_stride, check_weights
from ..files.scenes import lattice_size, parse_resolution
from .names import ALPHA_REF, parse


def lattice_pixels(film: tuple[int, int], stride: int) -> int:
    """The pixels a lattice of ``stride`` keeps of a film (W, H)."""
    return math.prod(lattice_size(film, stride))


@dataclass(frozen=True)
class Ceiling:
    learn_spp: int
    iterations: int


@dataclass(frozen=True)
class LearnerComparison:
    learn_spp: tuple[int, ...]
    iterations: tuple[int, ...]
    ceiling: Ceiling
    render_spp: int | None = None   # each K's final render; None: the budget's N


@dataclass(frozen=True)
class FilmStudy:
    lattice: int
    films: tuple[int, ...]
    iterations: int
    seeds: int
    spp: int | None = None              # None: the budget's N
    groundtruth_spp: int | None = None  # None: the budget's


@dataclass(frozen=True)
class Timing:
    rounds: int
    render_spp: int | None = None   # None: that of `localbalance time`
    max_rounds: int | None = None   # with target_se: rounds on to it
    target_se: float | None = None


@dataclass(frozen=True)
class Display:
    stride: int
    spp: int
    groundtruth_spp: int


@dataclass(frozen=True)
class Seeds:
    render: tuple[int, ...]
    render_others: int
    groundtruth: int


def _typed(cls, entry: Mapping | None):
    """A dataclass of one of the budget's sub-objects (lists as tuples), None for None."""
    if entry is None:
        return None
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in entry.items()})


@dataclass(frozen=True)
class Budget:
    name: str
    resolution: int | str        # the film: a width, or WIDTHxHEIGHT
    stride: int
    spp: int                     # N
    max_depth: int
    groundtruth_spp: int
    learn_spp: tuple[int, ...]   # the curves' M
    iterations: tuple[int, ...]  # the curves' K
    shown_learn_spp: Mapping[str, int]   # per scene, and "default"
    shown_iterations: tuple[int, ...]
    alpha0: tuple[float, ...]
    learner_comparison: LearnerComparison
    film_study: FilmStudy
    timing: Timing
    seeds: Seeds
    display: Display | None = None   # None: the pictures are the measurement's renders

    @classmethod
    def of(cls, name: str, entry: Mapping) -> Budget:
        """The budget ``name`` of a schema-valid configuration's ``budgets``, checked
        (``check``); ValueError naming the key."""
        comparison = dict(entry["learner_comparison"])
        comparison["ceiling"] = Ceiling(**comparison["ceiling"])
        budget = cls(
            name=name, resolution=entry["resolution"], stride=entry["stride"], spp=entry["spp"],
            max_depth=entry["max_depth"], groundtruth_spp=entry["groundtruth_spp"],
            learn_spp=tuple(entry["learn_spp"]), iterations=tuple(entry["iterations"]),
            shown_learn_spp=dict(entry["shown_learn_spp"]),
            shown_iterations=tuple(entry["shown_iterations"]), alpha0=tuple(entry["alpha0"]),
            learner_comparison=_typed(LearnerComparison, comparison),
            film_study=_typed(FilmStudy, entry["film_study"]), timing=_typed(Timing, entry["timing"]),
            seeds=_typed(Seeds, entry["seeds"]), display=_typed(Display, entry.get("display")))
        budget.check()
        return budget

    # ------------------------------------------------------------------- derived counts

    @property
    def film(self) -> tuple[int, int]:
        """The film's (width, height)."""
        return parse_resolution(self.resolution)

    @property
    def pixels(self) -> int:
        """The pixels of its lattice of the film."""
        return lattice_pixels(self.film, self.stride)

    @property
    def film_spp(self) -> int:
        """N of the film study's renders."""
        return self.film_study.spp or self.spp

    @property
    def film_groundtruth_spp(self) -> int:
        """Samples per pixel of the film study's ground truths."""
        return self.film_study.groundtruth_spp or self.groundtruth_spp

    def on_lattice(self, stride: int, spp: int) -> Budget:
        """The same budget on another lattice of its film and at another N (the display's)."""
        return replace(self, stride=stride, spp=spp)

    def shown_M(self, scene: str) -> int:
        """M of the figures that show renders (all but the curves, learners, scenes and
        colour map): the scene's own value, else the default."""
        return self.shown_learn_spp.get(scene, self.shown_learn_spp["default"])

    def name_spp(self, N: int) -> int | None:
        """A render name's N part: None where N is the budget's own."""
        return None if N == self.spp else N

    def learners_spp(self, M: int, K: int) -> int | None:
        """A name's N part for a learners' series of ``M`` up to ``K`` iterations: ``M·K +
        render_spp`` where ``learner_comparison`` has a ``render_spp`` (the final render's
        samples at K, which measure the weights' V), else the budget's N."""
        R = self.learner_comparison.render_spp
        return self.name_spp(self.spp if R is None else M * K + R)

    def film_part(self, F: int) -> int | None:
        """A name's film part: None where an F² film at the film study's stride is the budget's own."""
        own = self.film == (F, F) and self.stride == F // self.film_study.lattice
        return None if own else F

    def film_stride(self, F: int) -> int:
        """The stride of the film study's lattice on an F² film."""
        return F // self.film_study.lattice

    def render_seeds(self, scene: str, name: str, count: int | None = None) -> list[int]:
        """The render seeds a figure asks of one of its renders: the first ``count`` (a
        figure that compares all its renders over that many seeds), else all for
        references and the shown M (α₀ = 0.5, the budget's N and film) and the first
        ``render_others`` for the rest."""
        every = self.seeds.render
        if count is not None:
            return list(every[:count])
        r = parse(name)
        headline = r.spp is None and r.film is None and (
            r.learning == "none" or (r.M == self.shown_M(scene) and r.alpha0 == ALPHA_REF))
        return list(every) if headline else list(every[: self.seeds.render_others])

    @classmethod
    def has(cls, key: str) -> bool:
        """Whether ``key`` is one of a budget's configuration keys (the claims' assumptions
        name some of them)."""
        return key in {f.name for f in fields(cls)} - {"name"}

    def value(self, key: str):
        """The field of configuration key ``key``."""
        if not self.has(key):
            raise KeyError(f"budget {self.name} has no key {key!r}")
        return getattr(self, key)

    # ------------------------------------------------------------------- the checks

    def check(self) -> None:
        """ValueError naming the budget and the key when one of its learning budgets M·K
        exceeds its N (method.run.Configuration's own check, for every render the budget
        asks for), an α₀ lies outside the region, or a stride or film does not divide."""
        where = f"config budgets.{self.name}"
        comparison, films = self.learner_comparison, self.film_study
        M_learners, K_learners = max(comparison.learn_spp), max(comparison.iterations)
        budgets = (  # (the key of N, N, M, K, the keys of M and K)
            ("spp", self.spp, max(self.learn_spp + tuple(self.shown_learn_spp.values())),
             max(self.iterations + self.shown_iterations), "learn_spp, shown_learn_spp, iterations"),
            ("learner_comparison.render_spp" if comparison.render_spp is not None else "spp",
             self.learners_spp(M_learners, K_learners) or self.spp, M_learners, K_learners, "learner_comparison"),
            ("spp", self.spp, comparison.ceiling.learn_spp, comparison.ceiling.iterations,
             "learner_comparison.ceiling"),
            ("film_study.spp", self.film_spp, max(self.shown_learn_spp.values()), films.iterations,
             "shown_learn_spp, film_study.iterations"))
        if self.display is not None:   # the pictures' renders: the shown M and K, the learners' largest
            budgets += (("display.spp", self.display.spp, max(self.shown_learn_spp.values()),
                         max(self.shown_iterations), "shown_learn_spp, shown_iterations"),
                        ("display.spp", self.display.spp, M_learners, K_learners, "learner_comparison"))
        for spp_key, N, M, K, keys in budgets:
            try:
                check_learning_budget(N, M, K)
            except ValueError as e:
                raise ValueError(f"{where}: {e}; allowed: M*K <= N (lower {keys}, or raise {spp_key})") from None
        for alpha0 in self.alpha0:
            try:
                check_weights((1 - alpha0, alpha0))
            except ValueError as e:
                raise ValueError(f"{where}.alpha0: {alpha0:g}: {e}") from None
        for key, lattice in (("stride", self), ("display.stride", self.display)):
            try:
                if lattice is not None:
                    check_stride(lattice.stride, self.film)
            except ValueError as e:
                raise ValueError(f"{where}.{key}: {e}; allowed: a divisor of the film's width and height") from None
        for F in films.films:
            if F % films.lattice:
                raise ValueError(f"{where}.film_study.films: {F} is not a multiple of the lattice "
                                 f"{films.lattice}; allowed: films of lattice x stride pixels")
        if self.timing.max_rounds is not None:   # optional: rounds to a target (the schema asks for target_se with it)
            try:
                check_max_rounds(self.timing.max_rounds, self.timing.rounds)
            except ValueError as e:
                raise ValueError(f"{where}.timing.max_rounds: {e}") from None
