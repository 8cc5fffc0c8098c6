"""What one series renders, as data: the options of ``localbalance render`` but those of
the job that runs it (the scene, --out, --seed, --variant, --threads).

The pipeline's plan makes a ``RenderSpec`` per series, a render rule passes its command
line (``argv``, written here and nowhere else), ``localbalance batch`` reads each series'
as JSON (``to_json``, ``from_json``), and the CLI's parser gives one back
(``of_namespace``): tests/test_render_spec.py checks that every planned job's spec comes
back whole through the parser. Pure Python, so that the DAG builds without Mitsuba.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields

from . import defaults
from .vocabulary import MODES, PAPER_LEARNER, PAPER_OBJECTIVE

NO_ITERATIONS = (0,)   # a reference's (learning none) K: the CLI's default


@dataclass(frozen=True)
class RenderSpec:
    """``localbalance render``'s options, by the names of its argparse destinations."""

    strategies: int = defaults.STRATEGY_COUNT
    learning: str = MODES[0]
    iterations: tuple[int, ...] = NO_ITERATIONS   # every K rendered from one learning run
    learn_spp: int = 0                            # M
    learner: str = PAPER_LEARNER
    objective: str = PAPER_OBJECTIVE
    alpha0: float | None = None                   # two strategies' starting BRDF weight
    weights0: tuple[float, ...] | None = None     # or every strategy's
    spp: int = defaults.SPP                       # N, learning included
    resolution: tuple[int, int] | None = None     # the film (W, H); None: the scene's
    stride: int = defaults.STRIDE
    max_depth: int = defaults.MAX_DEPTH
    pixel_centres: bool = False
    exclude_learning_samples: bool = False

    # ------------------------------------------------------------------- the command line

    def argv(self) -> list[str]:
        """The ``localbalance render`` options that give this spec, defaults left out but N,
        the film, the stride and the depth (a job's command line says its counts)."""
        args = ["--strategies", str(self.strategies), "--learning", self.learning]
        if self.learning != MODES[0]:
            args += ["--iterations", ",".join(map(str, self.iterations)), "--learn-spp", str(self.learn_spp)]
            args += [] if self.learner == PAPER_LEARNER else ["--learner", self.learner]
            args += [] if self.objective == PAPER_OBJECTIVE else ["--objective", self.objective]
        if self.alpha0 is not None:
            args += ["--alpha0", f"{self.alpha0:g}"]
        if self.weights0 is not None:
            args += ["--weights0", ",".join(f"{w:g}" for w in self.weights0)]
        args += ["--spp", str(self.spp)]
        if self.resolution is not None:
            w, h = self.resolution
            args += ["--resolution", str(w) if w == h else f"{w}x{h}"]
        args += ["--stride", str(self.stride), "--max-depth", str(self.max_depth)]
        args += ["--pixel-centres"] if self.pixel_centres else []
        args += ["--exclude-learning-samples"] if self.exclude_learning_samples else []
        return args

    @classmethod
    def of_namespace(cls, args) -> RenderSpec:
        """The spec of ``localbalance render``'s parsed arguments."""
        return cls(**{f.name: getattr(args, f.name) for f in fields(cls)})

    # ------------------------------------------------------------------- as data

    def to_json(self) -> str:
        """One line of JSON, every field (a batch's series)."""
        return json.dumps(asdict(self), separators=(",", ":"))

    @classmethod
    def from_json(cls, text: str) -> RenderSpec:
        """The spec of ``to_json``'s text; ValueError naming what is wrong and what is allowed."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise ValueError(f"not JSON ({e.msg} at character {e.pos})") from None
        names = [f.name for f in fields(cls)]
        if not isinstance(data, dict):
            raise ValueError(f"must be a JSON object, got {text!r}")
        if set(data) - set(names):
            raise ValueError(f"unknown keys {sorted(set(data) - set(names))}; allowed: {', '.join(names)}")
        for key, value in data.items():
            kind, optional = _KINDS[key]
            if not (value is None and optional or _is(value, kind)):
                raise ValueError(f"{key}: must be {_WORDS[kind]}{' or null' if optional else ''}, got {value!r}")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})


# each field's JSON kind, and whether it may be null
_KINDS = {"strategies": (int, False), "learning": (str, False), "iterations": ("ints", False),
          "learn_spp": (int, False), "learner": (str, False), "objective": (str, False),
          "alpha0": (float, True), "weights0": ("numbers", True), "spp": (int, False),
          "resolution": ("ints", True), "stride": (int, False), "max_depth": (int, False),
          "pixel_centres": (bool, False), "exclude_learning_samples": (bool, False)}
_WORDS = {int: "an integer", str: "a string", float: "a number", bool: "true or false",
          "ints": "a list of integers", "numbers": "a list of numbers"}


def _is(value, kind) -> bool:
    """Whether a JSON value is of ``kind`` (booleans are no numbers here)."""
    if kind == "ints":
        return isinstance(value, list) and bool(value) and all(_is(v, int) for v in value)
    if kind == "numbers":
        return isinstance(value, list) and bool(value) and all(_is(v, float) for v in value)
    if kind is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if kind is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, kind)
