"""The catalogue (render names, seeds, figures) and the content stamps, as pure functions."""

import os
from pathlib import Path

import pytest
import yaml

from localbalance.pipeline import catalogue
from localbalance.pipeline import provenance

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def config_for(budget, **changes):
    return {**CONFIG, "budget": budget, **changes}


@pytest.mark.parametrize("name", ["s2-none", "s3-none", "s2-global-M32-K8", "s2-direct-M128-K16",
                                  "s2-global-M8-K2-a0.1", "s3-global-M512-K1", "s2-global-M32",
                                  "s2-global-M32-K8-grid", "s2-global-M32-K8-grid-reuse-pooled",
                                  "s2-global-M32-a0.1-newton-pooled-efficiency", "s3-direct-M8-K1-efficiency"])
def test_names_round_trip(name):
    assert str(catalogue.parse(name)) == name


@pytest.mark.parametrize("name", ["s4-none", "s2-none-K1", "s2-global", "s2-global-K8", "x", "s2-none-M8",
                                  "s2-none-grid", "s2-global-M8-K2-newton", "s2-global-M8-K2-foo",
                                  "s2-global-M8-K2-efficiency-grid", "s2-global-M8-K2-variance"])
def test_bad_names_name_the_grammar(name):
    with pytest.raises(ValueError, match="does not match"):
        catalogue.parse(name)


def test_series_reference_and_folders():
    r = catalogue.parse("s2-global-M32-K8-a0.3")
    assert (r.series, r.reference, r.K, r.alpha0) == ("s2-global-M32-a0.3", "s2-none", 8, 0.3)
    assert catalogue.render_folder("R", "box", 2, "s2-global-M32-K8") == "R/renders/box/seed2/s2-global-M32/K8"
    assert catalogue.render_folder("R", "box", 2, "s2-none") == "R/renders/box/seed2/s2-none"


def test_cli_arguments_render_every_k_the_figures_ask_of_the_series():
    config = config_for("default")
    ks_of = catalogue.series_iterations(config)
    budget = CONFIG["budgets"]["default"]
    args = catalogue.cli_arguments("s2-global-M128-a0.1", ks_of)
    ks = args[args.index("--iterations") + 1]
    assert ks == ",".join(map(str, sorted(set(budget["iterations"]))))
    assert args[args.index("--alpha0") + 1] == "0.1" and args[args.index("--learn-spp") + 1] == "128"
    assert "--learner" not in args and "--objective" not in args
    three = catalogue.cli_arguments("s3-none", ks_of)
    assert "--alpha0" not in three and three[:4] == ["--strategies", "3", "--learning", "none"]
    # the converged ceiling renders its one K; a learner's series names its learner and objective
    ceiling = budget["learner_comparison"]["ceiling"]
    args = catalogue.cli_arguments(f"s2-global-M{ceiling['learn_spp']}", ks_of)
    assert args[args.index("--iterations") + 1] == str(ceiling["iterations"])
    args = catalogue.cli_arguments("s2-global-M128-grid-reuse-pooled-efficiency", ks_of)
    assert args[args.index("--learner") + 1] == "grid-reuse-pooled"
    assert args[args.index("--objective") + 1] == "efficiency"
    assert args[args.index("--iterations") + 1] == ",".join(map(str, budget["learner_comparison"]["iterations"]))
    with pytest.raises(ValueError, match="no figure renders s2-global-M6"):
        catalogue.cli_arguments("s2-global-M6", ks_of)


def test_learners_figure_has_every_learner_on_every_seed():
    config = config_for("default")
    budget = CONFIG["budgets"]["default"]
    fig = catalogue.figures(config)[CONFIG["learner_comparison"]["figure"]]
    assert fig.kind == "learners" and fig.every_seed and list(fig.renders) == CONFIG["scenes"]
    learners = {catalogue.parse(n).learner for n in fig.renders["cornell-box"]}
    assert learners == set(CONFIG["learner_comparison"]["learners"])
    assert {catalogue.parse(n).strategies for n in fig.renders["bathroom"]} == {3}
    triples = set(catalogue.renders(config))
    every = budget["seeds"]["render"]
    for scene, name in fig.rows():
        assert {(scene, seed, name) for seed in every} <= triples
    with pytest.raises(ValueError, match="unknown learner 'nope'"):
        catalogue.figures({**config, "learner_comparison": {**CONFIG["learner_comparison"], "learners": ["nope"]}})


def test_headline_renders_have_every_seed():
    budget = {**CONFIG["budgets"]["default"], "seeds": {"render": [1, 2, 3], "render_others": 1}}
    M = catalogue.shown_learn_spp(budget, "statue")
    assert catalogue.seeds(budget, "statue", "s2-none") == [1, 2, 3]
    assert catalogue.seeds(budget, "statue", f"s2-global-M{M}-K8") == [1, 2, 3]
    assert catalogue.seeds(budget, "statue", "s2-global-M32-K8") == [1]
    assert catalogue.seeds(budget, "statue", f"s2-global-M{M}-K8-a0.1") == [1]


def test_figures_follow_the_config():
    figs = catalogue.figures(config_for("smoke"))
    assert sorted(figs) == [f"fig{n:02d}" for n in range(1, 16)]
    assert figs["fig06"].stem == "fig06_renders_cornell_box" and figs["fig06"].kind == "comparison"
    assert figs["fig10"].stem == "fig10_bathroom_three_strategies"
    rows = figs["fig06"].rows()
    assert rows[0] == ("cornell-box", "s2-none") and len(rows) == 1 + 2 * 2
    # a scene left out drops its figures; a new scene needs only its settings entry
    only = catalogue.figures(config_for("smoke", scenes=["statue"], convergence_scene="statue"))
    assert "fig02" not in only and "fig07" in only and list(only["fig12"].renders) == ["statue"]
    new = config_for("smoke", scenes=["statue", "kitchen"], convergence_scene="statue",
                     scene_settings={**CONFIG["scene_settings"], "kitchen": {"curves": "fig16"}})
    assert catalogue.figures(new)["fig16"].stem == "fig16_efficiency_kitchen"


def test_series_jobs_cover_every_render_once():
    config = config_for("default")
    jobs = catalogue.series(config)
    assert len(jobs) == len(set(jobs))
    assert {(s, seed, catalogue.parse(n).series) for s, seed, n in catalogue.renders(config)} == set(jobs)


def test_budget_check_is_configurations_own():
    bad = {**CONFIG["budgets"]["smoke"], "spp": 8}
    with pytest.raises(ValueError, match="budgets.smoke: the total budget N = 8 must be at least the learning budget"):
        catalogue.check_budget("smoke", bad)
    comparison = CONFIG["budgets"]["default"]["learner_comparison"]
    bad = {**CONFIG["budgets"]["default"], "learner_comparison": {
        **comparison, "ceiling": {"learn_spp": 4096, "iterations": 6}}}
    with pytest.raises(ValueError, match=r"M\*K = 4096\*6 = 24576.*learner_comparison.ceiling"):
        catalogue.check_budget("default", bad)
    for name, budget in CONFIG["budgets"].items():
        catalogue.check_budget(name, budget)


def test_default_budget_keeps_the_learning_to_a_quarter():
    budget = CONFIG["budgets"]["default"]
    M = catalogue.shown_learn_spp(budget, "cornell-box")
    assert M == 128 and 128 in budget["learn_spp"] and 32 in budget["learn_spp"]
    assert max(budget["learn_spp"]) * max(budget["iterations"]) <= budget["spp"] / 4
    assert len(budget["seeds"]["render"]) >= 3 and len(CONFIG["budgets"]["smoke"]["seeds"]["render"]) == 1


def test_closure_follows_relative_absolute_and_function_level_imports():
    """Caught: relative imports resolved from the package's top instead of the importing
    module's subpackage (method.run's ``from .passes`` then names no module)."""
    cli = set(provenance.closure("cli"))
    assert cli >= {"cli", "method.run", "method.integrator", "method.passes", "learning.sums", "files.scenes"}
    assert "method.integrator" not in provenance.closure(ROOT / "workflow/scripts/material_ids.py")
    assert {"figures.draw", "measure.analysis"} <= set(provenance.closure(ROOT / "workflow/scripts/plot.py"))
    assert "method.run" not in provenance.closure(ROOT / "workflow/scripts/plot.py")


def test_closure_has_every_package_init_on_the_way():
    """Python runs a package's ``__init__`` before its modules: editing one must rerun the jobs
    of every module below it. Caught: the closure without the ``__init__`` entries."""
    closure = set(provenance.closure("measure.metrics"))
    assert closure == {"__init__", "backend", "measure", "measure.metrics"}, closure


def test_stamps_change_only_with_content(tmp_path):
    first = provenance.stamps(tmp_path, "vocabulary")
    assert [Path(p).name for p in first] == ["__init__.sha256", "backend.sha256", "vocabulary.sha256"]
    first = first[-1:]
    os.utime(first[0], (1, 1))
    provenance.stamps(tmp_path, "vocabulary")
    assert os.stat(first[0]).st_mtime == 1      # unchanged content: untouched
    Path(first[0]).write_text("stale")
    provenance.stamps(tmp_path, "vocabulary")
    assert os.stat(first[0]).st_mtime > 1 and Path(first[0]).read_text() != "stale"
