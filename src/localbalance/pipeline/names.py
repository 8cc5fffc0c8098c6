"""The names of renders and series, and their grammar: a pure function of the name.

- ``s{S}-none``: a reference, equal weights of S strategies;
- ``s{S}-{mode}-M{M}-K{K}[-a{α₀}][-{learner}][-efficiency]``: learned weights (α₀ only
  when not 0.5, the learner only when not newton, the objective only when not variance);
- either followed by ``-N{N}`` when its total budget N is not the budget's ``spp``, and
  ``-f{F}`` when its film is F² (at the stride that keeps the film study's lattice)
  rather than the budget's.

A learned render is one K of a *series*, ``s{S}-{mode}-M{M}[...]``: one learning run
renders every K of it (``method.run.run_series``) into ``<series folder>/K{K}``. A
reference is relative to the equal weights of its own S, N and film.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, replace

from ..learning.learners import LEARNERS
from ..vocabulary import LEARNED_MODES, OBJECTIVES, PAPER_LEARNER, PAPER_OBJECTIVE, STRATEGIES, reference_weights

ALPHA_REF = reference_weights(2)[1]
NEWTON, VARIANCE = PAPER_LEARNER, PAPER_OBJECTIVE   # left out of the names
_S = "[" + "".join(map(str, STRATEGIES)) + "]"
_MODE = "|".join(LEARNED_MODES)
_LEARNER = "|".join(sorted((n for n in LEARNERS if n != NEWTON), key=len, reverse=True))
_OBJECTIVE = "|".join(o for o in OBJECTIVES if o != VARIANCE)
_SUFFIX = rf"(-a0\.[0-9]+)?(-({_LEARNER}))?(-({_OBJECTIVE}))?"
_FILM = r"(-N[0-9]+)?(-f[0-9]+)?"
RENDER_NAME = rf"s{_S}-(none|({_MODE})-M[0-9]+-K[0-9]+{_SUFFIX}){_FILM}"
SERIES_NAME = rf"s{_S}-(none|({_MODE})-M[0-9]+{_SUFFIX}){_FILM}"
_PARTS = re.compile(rf"s(?P<S>{_S})-(?P<learning>none|{_MODE})"
                    r"(?:-M(?P<M>[0-9]+))?(?:-K(?P<K>[0-9]+))?(?:-a(?P<a0>0\.[0-9]+))?"
                    rf"(?:-(?P<learner>{_LEARNER}))?(?:-(?P<objective>{_OBJECTIVE}))?"
                    r"(?:-N(?P<N>[0-9]+))?(?:-f(?P<film>[0-9]+))?")


@dataclass(frozen=True)
class RenderName:
    """The parts of a render (or series) name; ``spp`` and ``film`` None: the budget's."""

    strategies: int
    learning: str = "none"
    M: int | None = None
    K: int | None = None
    alpha0: float = ALPHA_REF
    learner: str = NEWTON
    objective: str = VARIANCE
    spp: int | None = None
    film: int | None = None

    def __str__(self) -> str:
        name = f"s{self.strategies}-none"
        if self.learning != "none":
            name = f"s{self.strategies}-{self.learning}-M{self.M}"
            name += "" if self.K is None else f"-K{self.K}"
            name += "" if self.alpha0 == ALPHA_REF else f"-a{self.alpha0:g}"
            name += "" if self.learner == NEWTON else f"-{self.learner}"
            name += "" if self.objective == VARIANCE else f"-{self.objective}"
        name += "" if self.spp is None else f"-N{self.spp}"
        return name + ("" if self.film is None else f"-f{self.film}")

    @property
    def series(self) -> str:
        """The series this render is one K of (a reference is its own series)."""
        return str(replace(self, K=None))

    @property
    def reference(self) -> str:
        """The reference of this render: equal weights of its strategy count, N and film."""
        return str(RenderName(self.strategies, spp=self.spp, film=self.film))


@functools.cache
def parse(name: str) -> RenderName:
    """RenderName of a render or series name (once per name: it is frozen); ValueError
    naming the grammar otherwise."""
    m = _PARTS.fullmatch(name)
    if m is None or (m["learning"] == "none") != (m["M"] is None) or (
            m["learning"] == "none" and (m["K"] or m["learner"] or m["objective"])):
        raise ValueError(f"render name {name!r} does not match {RENDER_NAME} (or a series, {SERIES_NAME})")
    return RenderName(int(m["S"]), m["learning"], int(m["M"]) if m["M"] else None,
                      int(m["K"]) if m["K"] else None, float(m["a0"]) if m["a0"] else ALPHA_REF,
                      m["learner"] or NEWTON, m["objective"] or VARIANCE,
                      int(m["N"]) if m["N"] else None, int(m["film"]) if m["film"] else None)


def series_out(folder: str, series: str) -> str:
    """The ``--out`` of one series rendered into ``folder``: the folder itself for a
    reference, ``folder/K{K}`` for a learning run (the CLI puts each K there)."""
    return folder if parse(series).learning == "none" else f"{folder}/K{{K}}"


def render_name(strategies: int, learning: str = "none", M: int | None = None, K: int | None = None,
                alpha0: float = ALPHA_REF, learner: str = NEWTON, objective: str = VARIANCE,
                spp: int | None = None, film: int | None = None) -> str:
    return str(RenderName(strategies, learning, M, K, alpha0, learner, objective, spp, film))


def with_learner(name: str, learner: str) -> str:
    """A render's name with another learner (the same counts, weights and film)."""
    return str(replace(parse(name), learner=learner))


def display_name(name: str) -> str:
    """A render's name on the display lattice: without its N part (the display has one N)."""
    return str(replace(parse(name), spp=None))
