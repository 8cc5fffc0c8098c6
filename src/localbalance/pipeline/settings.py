"""The pipeline's configuration by name: ``read_config`` reads config/config.yaml as the
workflow's rules see it (checked against the schema, which fills in its defaults), and
``Settings.of`` gives it typed, each budget a ``Budget`` checked once."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import yaml

from .budget import Budget

# the checkout's configuration and its schema (the workflow's files, not the package's data)
ROOT = Path(__file__).resolve().parents[3]
CONFIG = ROOT / "config" / "config.yaml"
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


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
    budgets: Mapping[str, Budget]              # every budget, by name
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
        """ValueError naming the key where a budget fails its checks (``Budget.check``)."""
        return cls(config["budget"], {name: Budget.of(name, b) for name, b in config["budgets"].items()},
                   tuple(config["scenes"]),
                   {s: SceneSettings(e["exposure"], e["learner_strategies"])
                    for s, e in config["scene_settings"].items()},
                   {n: FigureEntry(e["shows"], e.get("scene")) for n, e in config["figures"].items()},
                   tuple(config["learner_comparison"]["learners"]), config["learner_comparison"]["objective_learner"],
                   tuple(config["film_study"]["scenes"]), config["variant"], config["render_threads"],
                   config["validation"]["false_alarm_rate"])

    @property
    def budget(self) -> Budget:
        """The budget that runs."""
        return self.budgets[self.budget_name]


def validated(config: dict) -> dict:
    """``config`` checked against the workflow's schema, which fills in its defaults, as
    common.smk's validate does; returned for chaining."""
    from snakemake.utils import validate   # the workflow's own check (a render job never needs it)

    validate(config, str(SCHEMA))
    return config


def read_config(path: str | Path = CONFIG) -> dict:
    """A configuration file as the workflow's rules see it (``validated``)."""
    return validated(yaml.safe_load(Path(path).read_text(encoding="utf-8")))

