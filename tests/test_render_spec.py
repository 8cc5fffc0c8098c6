"""The render spec (localbalance.render_spec): every job the plan makes, of every budget,
comes back whole from its command line through the CLI's own parser and from its JSON,
and a bad JSON spec is refused in one line naming the field."""

import pytest

from localbalance import cli
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import read_config
from localbalance.render_spec import RenderSpec

CONFIG = read_config()


def planned_specs(budget: str) -> list[RenderSpec]:
    """The spec of every series the plan of ``budget`` renders: alone, in a batch, on the
    display lattice."""
    plan = build_plan({**CONFIG, "budget": budget})
    specs = [plan.render_spec(series) for _, _, series in plan.series]
    specs += [plan.display_spec(series) for _, series in plan.display_jobs]
    specs += [plan.display_spec(s) for series in plan.display_batches.values() for s in series]
    return specs


@pytest.mark.parametrize("budget", ["smoke", "default", "paper"])
def test_every_planned_spec_round_trips_through_the_clis_parser(budget):
    """Caught: argv() leaving out --learner (the learners' series came back as Newton's)."""
    parser = cli.build_parser()
    specs = planned_specs(budget)
    assert len(specs) > 10 and {s.learner for s in specs} > {"newton"}
    for spec in specs:
        parsed = parser.parse_args(["render", "scene.xml", "--out", "out/K{K}", *spec.argv()])
        assert RenderSpec.of_namespace(parsed) == spec, spec.argv()
        assert RenderSpec.from_json(spec.to_json()) == spec


def test_a_non_square_film_round_trips():
    """Caught: argv() writing the film as HxW."""
    spec = RenderSpec(resolution=(64, 32), stride=4)
    assert spec.argv()[spec.argv().index("--resolution") + 1] == "64x32"
    parsed = cli.build_parser().parse_args(["render", "s.xml", "--out", "o", *spec.argv()])
    assert RenderSpec.of_namespace(parsed) == spec


@pytest.mark.parametrize("text, message", [
    ('{"spp": "16"}', "spp: must be an integer, got '16'"),
    ('{"alpha0": true}', "alpha0: must be a number or null, got True"),
    ('{"iterations": []}', "iterations: must be a list of integers"),
    ('{"seed": 2}', "unknown keys ['seed']; allowed: strategies, learning"),
    ("[1]", "must be a JSON object, got '[1]'"),
    ("{bad", "not JSON"),
])
def test_a_bad_spec_is_refused_naming_its_field(text, message):
    with pytest.raises(ValueError) as e:
        RenderSpec.from_json(text)
    assert message in str(e.value) and "\n" not in str(e.value)
