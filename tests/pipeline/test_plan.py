"""The plan (localbalance.pipeline.plan), its budget's seeds and checks (budget.Budget)
and the figure catalogue (catalogue): pure functions of the configuration."""

import copy
import dataclasses
import pickle
from pathlib import Path

import pytest

from localbalance.pipeline.budget import Budget
from localbalance.pipeline.catalogue import SHOWS, Figure, figures
from localbalance.pipeline.names import display_name, parse
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import Settings, read_config, validated

ROOT = Path(__file__).resolve().parents[2]
CONFIG = read_config()
LEARNERS_FIGURE = next(name for name, e in CONFIG["figures"].items() if e["shows"] == "learners")


def config_for(budget, **changes):
    """The checkout's configuration with a budget and top-level changes, validated (the
    schema's defaults filled in, as the workflow's rules see it)."""
    return validated(copy.deepcopy({**CONFIG, "budget": budget, **changes}))


def catalogue_of(config):
    """The figure catalogue of a validated configuration."""
    return figures(Settings.of(config))


def budget_of(name: str, entry: dict | None = None) -> Budget:
    """The checkout's budget ``name`` (or ``entry`` under that name), typed and checked."""
    return Budget.of(name, CONFIG["budgets"][name] if entry is None else entry)


def study_N(counts: dict, M: int) -> int:
    """N of a learners' series of M: M times its largest K plus its final render's samples."""
    return M * max(counts["iterations"]) + counts["render_spp"]


def test_series_reference_and_folders():
    r = parse("s2-global-M32-K8-a0.3")
    assert (r.series, r.reference, r.K, r.alpha0) == ("s2-global-M32-a0.3", "s2-none", 8, 0.3)
    r = parse("s2-direct-M128-K8-N4096-f64")
    assert (r.series, r.reference, r.spp, r.film) == ("s2-direct-M128-N4096-f64", "s2-none-N4096-f64", 4096, 64)
    plan = build_plan(config_for("default"))
    M = budget_of("default").shown_M("cornell-box")
    assert plan.render_folder("R", "cornell-box", 2, f"s2-global-M{M}-K8") == f"R/renders/cornell-box/seed2/s2-global-M{M}/K8"
    assert plan.render_folder("R", "cornell-box", 2, "s2-none") == "R/renders/cornell-box/seed2/s2-none"
    with pytest.raises(ValueError, match="no figure renders cornell-box s2-global-M6 on seed 2"):
        plan.job_folder("R", "cornell-box", 2, "s2-global-M6-K1")


def test_batched_series_live_in_their_group_folder():
    """The learners' own series render together per scene and seed (one job's folder holds
    them); a series another figure shows too renders alone. Caught: a series shared by the
    learners' and another figure put into the batch (the figures' groups not intersected)."""
    N = study_N(CONFIG["budgets"]["smoke"]["learner_comparison"], 8)
    plan = build_plan(config_for("smoke"))
    batch = plan.batches["cornell-box", 1, "learners"]
    assert f"s2-global-M8-grid-N{N}" in batch and "s2-none" not in batch   # the ceiling's reference is all's
    assert (plan.job_folder("R", "cornell-box", 1, f"s2-global-M8-K2-grid-N{N}")
            == "R/renders/cornell-box/seed1/learners")
    assert (plan.render_folder("R", "cornell-box", 1, f"s2-global-M8-K2-grid-N{N}")
            == f"R/renders/cornell-box/seed1/learners/s2-global-M8-grid-N{N}/K2")
    assert plan.job_folder("R", "cornell-box", 1, "s2-none") == "R/renders/cornell-box/seed1/s2-none"
    # the default budget: each M of the learners has its own N, and their references too
    plan = build_plan(config_for("default"))
    counts = CONFIG["budgets"]["default"]["learner_comparison"]
    for M in counts["learn_spp"]:
        N = study_N(counts, M)
        assert f"s2-global-M{M}-grid-N{N}" in plan.batches["statue", 1, "learners"]
        assert ("statue", 1, f"s2-none-N{N}") in plan.renders
    for config in (config_for("smoke"), config_for("default")):
        plan = build_plan(config)
        for (scene, seed, group), series in plan.batches.items():
            for fig in plan.figures.values():
                shown = {parse(n).series for s, n in fig.rows()
                         if s == scene and seed in plan.budget.render_seeds(s, n, fig.seeds)}
                assert fig.batch == group or not shown & set(series), (fig.name, scene, group)
        batched = [(sc, seed, s) for (sc, seed, _), ss in plan.batches.items() for s in ss]
        assert sorted(plan.jobs + batched) == sorted(plan.series) and len(set(batched)) == len(batched)


def test_render_specs_render_every_k_the_figures_ask_of_the_series():
    config = config_for("default")
    plan = build_plan(config)
    budget = CONFIG["budgets"]["default"]
    spec = plan.render_spec("s2-global-M128-a0.1")
    assert spec.iterations == tuple(sorted(set(budget["iterations"])))
    assert (spec.alpha0, spec.learn_spp, spec.learner, spec.objective) == (0.1, 128, "newton", "variance")
    assert (spec.spp, spec.resolution, spec.stride, spec.max_depth) == (
        budget["spp"], (budget["resolution"],) * 2, budget["stride"], budget["max_depth"])
    three = plan.render_spec("s3-none")
    assert three.alpha0 is None and (three.strategies, three.learning, three.iterations) == (3, "none", (0,))
    # the converged ceiling renders its one K; a learner's series names its learner and objective
    ceiling = budget["learner_comparison"]["ceiling"]
    assert plan.render_spec(f"s2-global-M{ceiling['learn_spp']}").iterations == (ceiling["iterations"],)
    N = study_N(budget["learner_comparison"], 128)
    spec = plan.render_spec(f"s2-global-M128-grid-reuse-pooled-efficiency-N{N}")
    assert (spec.learner, spec.objective, spec.spp) == ("grid-reuse-pooled", "efficiency", N)
    assert spec.iterations == tuple(budget["learner_comparison"]["iterations"])
    # the film study: its film at the stride that keeps its lattice
    study = budget["film_study"]
    F = study["films"][1]
    spec = plan.render_spec(f"s2-direct-M128-N{study['spp']}-f{F}")
    assert (spec.resolution, spec.stride) == ((F, F), F // study["lattice"])
    with pytest.raises(ValueError, match="no figure renders s2-global-M6"):
        plan.render_spec("s2-global-M6")


def test_learners_figure_has_every_learner_on_every_seed():
    config = config_for("default")
    budget = CONFIG["budgets"]["default"]
    plan = build_plan(config)
    fig = plan.figures[LEARNERS_FIGURE]
    assert fig.kind == "learners" and fig.seeds == len(budget["seeds"]["render"])
    assert list(fig.renders) == CONFIG["scenes"] and fig.batch == "learners"
    learners = {parse(n).learner for n in fig.renders["cornell-box"]}
    assert learners == set(CONFIG["learner_comparison"]["learners"])
    assert {parse(n).strategies for n in fig.renders["bathroom"]} == {3}
    triples = set(plan.renders)
    for scene, name in fig.rows():
        assert {(scene, seed, name) for seed in budget["seeds"]["render"]} <= triples
    with pytest.raises(ValueError, match="unknown learner 'nope'"):
        catalogue_of({**config, "learner_comparison": {**CONFIG["learner_comparison"], "learners": ["nope"]}})


def test_learners_figure_names_its_ceiling_and_its_timed_panel():
    """The ceiling is the configured Newton run at the budget's N (its M*K needs it), also
    when a learner has a larger M. Caught: the ceiling named at the learners' N (its name
    then -N4096, a render whose M*K = 6144 exceeds N)."""
    budget = CONFIG["budgets"]["default"]
    counts = budget["learner_comparison"]
    fig = catalogue_of(config_for("default"))[LEARNERS_FIGURE]
    jobs = set(build_plan(config_for("default")).jobs)   # the series rendered alone
    N = study_N(counts, max(counts["learn_spp"]))
    for scene in CONFIG["scenes"]:
        S = CONFIG["scene_settings"][scene]["learner_strategies"]
        ceiling = parse(fig.ceiling[scene])
        assert (ceiling.M, ceiling.K, ceiling.learner, ceiling.strategies, ceiling.spp) == (
            counts["ceiling"]["learn_spp"], counts["ceiling"]["iterations"], "newton", S, None)
        assert fig.ceiling[scene] in fig.renders[scene]
        timed = [parse(n) for n in fig.timed[scene]]
        assert str(timed[0]) == f"s{S}-none-N{N}"
        assert {(r.learner, r.objective, r.M, r.spp) for r in timed[1:]} == {
            (CONFIG["learner_comparison"]["objective_learner"], o, max(counts["learn_spp"]), N)
            for o in ("variance", "efficiency")}
        # every learner's series measures its weights at its largest K on render_spp samples,
        # but Newton at the shown M: the other figures' series at the budget's N, not rendered twice
        shown = budget_of("default").shown_M(scene)
        for r in map(parse, fig.renders[scene]):
            if r.learning == "none" or str(r) == fig.ceiling[scene]:
                continue
            if (r.learner, r.M) == ("newton", shown):
                assert r.spp is None and all((scene, seed, r.series) in jobs for seed in budget["seeds"]["render"]), r
            else:
                assert r.spp - r.M * max(counts["iterations"]) == counts["render_spp"], r
    # without a three-strategy figure no other figure renders the bathroom's Newton at three
    without = {n: e for n, e in CONFIG["figures"].items() if e["shows"] != "three_strategies"}
    alone = catalogue_of(config_for("default", figures=without))[LEARNERS_FIGURE]
    M = budget_of("default").shown_M("bathroom")
    assert f"s3-global-M{M}-K1-N{study_N(counts, M)}" in alone.renders["bathroom"]
    bigger = {**budget, "learner_comparison": {**counts, "learn_spp": [32, 2048], "iterations": [1]}}
    config = config_for("default", budgets={**CONFIG["budgets"], "default": bigger})
    fig = catalogue_of(config)[LEARNERS_FIGURE]
    assert parse(fig.ceiling["statue"]).M == counts["ceiling"]["learn_spp"]


def test_film_study_keeps_its_lattice_and_its_references():
    """Each film of the study renders both learning modes at the study's stride, against
    the reference of the same film and N. Caught: references without the film part (every
    film measured against the budget's film)."""
    budget = CONFIG["budgets"]["default"]
    study = budget["film_study"]
    plan = build_plan(config_for("default"))
    fig = plan.figures["fig14"]
    assert set(fig.films) == set(CONFIG["film_study"]["scenes"]) and fig.batch == "films"
    for scene, names in fig.films.items():
        assert len(names) == 2 * len(study["films"]) and set(names) <= set(fig.renders[scene])
        for name in names:
            r = parse(name)
            spec = plan.render_spec(r.series)
            (F, _), S = spec.resolution, spec.stride
            assert F // S == study["lattice"] and F in study["films"] and r.K == study["iterations"]
            assert spec.spp == study["spp"]
            assert parse(r.reference).film == r.film and parse(r.reference).spp == r.spp
            assert (r.film is None) == (F == budget["resolution"])
            # at least the study's seeds (more where another figure shows the render too)
            assert plan.seeds(scene, name)[: study["seeds"]] == budget["seeds"]["render"][: study["seeds"]]
            assert (scene, r.reference) in fig.rows()


def test_timing_stage_times_what_the_timed_figures_show():
    """Every render of the curves and comparison figures, and the learners' objective panel,
    is timed against its own reference; the convergence study and the film study are not.
    Caught: the bathroom's three-strategy renders timed against the two-strategy reference."""
    plan = build_plan(config_for("default"))
    for (scene, unit), names in plan.timings.items():
        reference = names[0]
        assert unit.startswith(reference + ".") and all(parse(n).reference == reference for n in names)
    for fig in plan.figures.values():
        timed = fig.kind in ("curves", "comparison")
        for scene, name in fig.rows():
            if timed:
                unit = plan.timing_of(scene, name, fig.name)
                assert plan.timings[scene, unit][0] == parse(name).reference, (fig.name, name)
    assert {names[0] for (scene, _), names in plan.timings.items() if scene == "bathroom"} == {
        "s2-none", "s3-none", f"s3-none-N{study_N(CONFIG['budgets']['default']['learner_comparison'], 128)}"}
    convergence = plan.figures["fig11"]
    assert all(plan.timing_of(s, n, "fig11") is None for s, n in convergence.rows() if "-a0" in n)
    assert all(plan.timing_of(s, n, "fig14") is None for s, names in plan.figures["fig14"].films.items() for n in names)


@pytest.mark.parametrize("budget", ["smoke", "default", "paper"])
def test_timing_units_time_each_render_once_and_each_figure_alone(budget):
    """Every timed render (but the references) is in exactly one unit, and a figure's units
    time its timed renders and nothing else, so `snakemake figNN` times only what it shows.
    Caught: one unit per scene and reference (fig06's then held fig02's curves too)."""
    plan = build_plan(config_for(budget))
    counts = {}
    for (scene, unit), names in plan.timings.items():
        for name in names[1:]:
            counts[scene, name] = counts.get((scene, name), 0) + 1
    timed = {(s, n) for fig in plan.figures.values() for s, names in fig.timed.items()
             for n in names if n != parse(n).reference}
    assert set(counts) == timed and set(counts.values()) == {1}
    for fig in plan.figures.values():
        units = {(s, n) for s, unit in plan.timing_units(fig.name) for n in plan.timings[s, unit]}
        assert units == {(s, n) for s, names in fig.timed.items() for n in names}, fig.name


@pytest.mark.parametrize("budget", ["smoke", "default", "paper"])
def test_pictures_have_the_configuration_of_their_numbers(budget):
    """Each render a figure draws is, on the display lattice, the configuration of the row
    whose numbers it shows (strategies, mode, M, K, α₀, learner, objective, depth, film),
    but the display's stride and N and one seed; without a display lattice, the
    measurement's render of the first seed. Caught: the learners' maps rendered without
    their --learner (the display series named without it)."""
    plan = build_plan(config_for(budget))
    budget_ = CONFIG["budgets"][budget]
    display = budget_.get("display")
    assert (display is None) == (budget == "paper")
    for fig in plan.figures.values():
        for scene, names in fig.display.items():
            for name in names:
                r = parse(name)
                measured = plan.render_spec(r.series)
                if display is None:
                    assert plan.display_folder("R", scene, name) == plan.render_folder(
                        "R", scene, budget_["seeds"]["render"][0], name)
                    continue
                shown = plan.display_spec(display_name(r.series))
                assert dataclasses.replace(shown, stride=measured.stride, spp=measured.spp,
                                           iterations=measured.iterations) == measured, (fig.name, name)
                assert (shown.stride, shown.spp) == (display["stride"], display["spp"])
                if r.K is not None:
                    assert r.K in shown.iterations
                folder = plan.display_folder("R", scene, name)
                assert folder.startswith(f"R/display/{scene}/seed{budget_['seeds']['render'][0]}/")
    if display is not None:
        assert display["stride"] < budget_["stride"]   # a finer lattice than the numbers'


def test_headline_renders_have_every_seed():
    budget = budget_of("default", {**CONFIG["budgets"]["default"],
                                   "seeds": {"render": [1, 2, 3], "render_others": 1, "groundtruth": 1001}})
    M = budget.shown_M("statue")
    assert budget.render_seeds("statue", "s2-none") == [1, 2, 3]
    assert budget.render_seeds("statue", f"s2-global-M{M}-K8") == [1, 2, 3]
    assert budget.render_seeds("statue", "s2-global-M32-K8") == [1]
    assert budget.render_seeds("statue", f"s2-global-M{M}-K8-a0.1") == [1]


def test_figures_follow_the_config():
    figs = catalogue_of(config_for("smoke"))
    assert sorted(figs) == sorted(CONFIG["figures"])
    assert figs["fig06"].stem == "fig06_renders_cornell_box" and figs["fig06"].kind == "comparison"
    assert figs["fig10"].stem == "fig10_bathroom_three_strategies"
    rows = figs["fig06"].rows()
    assert rows[0] == ("cornell-box", "s2-none") and len(rows) == 1 + 2 * 2
    # a scene left out drops its figures; a new scene needs its settings and its figures' entries
    statue = {**CONFIG["figures"], "fig11": {"shows": "convergence", "scene": "statue"}}
    only = catalogue_of(config_for("smoke", scenes=["statue"], figures=statue))
    assert "fig02" not in only and "fig07" in only and list(only["fig12"].renders) == ["statue"]
    new = config_for("smoke", scenes=["statue", "kitchen"], figures={**statue, "fig17": {"shows": "curves",
                                                                                         "scene": "kitchen"}},
                     scene_settings={**CONFIG["scene_settings"], "kitchen": {}})
    assert catalogue_of(new)["fig17"].stem == "fig17_efficiency_kitchen"


def test_series_jobs_cover_every_render_once():
    plan = build_plan(config_for("default"))
    assert len(plan.series) == len(set(plan.series))
    assert {(s, seed, parse(n).series) for s, seed, n in plan.renders} == set(plan.series)


def test_a_plan_reaches_a_rules_script_whole_and_its_params_trigger_sees_only_its_settings():
    """A rule hands its script the DAG's plan (Snakemake pickles the params); the params
    trigger reads the plan's repr, which must name its settings, not an address."""
    plan = build_plan(config_for("smoke"))
    copied = pickle.loads(pickle.dumps([plan]))[0]
    assert copied.settings == plan.settings and copied.renders == plan.renders
    assert repr(copied) == repr(plan) == repr(build_plan(config_for("smoke")))
    assert repr(plan) != repr(build_plan(config_for("default")))


def test_figure_kinds_are_the_registrys():
    """Every figure's kind is a module of the registry with its plot, and has its report
    caption; the smoke catalogue draws every kind.
    Caught: a kind added to the catalogue without its plot (KeyError in the plotting job)."""
    from localbalance.figures.kinds import FIGURE_KINDS, kind

    assert all(callable(kind(k).plot) for k in FIGURE_KINDS)
    assert set(FIGURE_KINDS) == {show.kind for show in SHOWS.values()}
    captions = {p.stem for p in (ROOT / "workflow/report").glob("*.rst")}
    assert set(FIGURE_KINDS) <= captions
    assert {f.kind for f in catalogue_of(config_for("smoke")).values()} == set(FIGURE_KINDS)
    with pytest.raises(ValueError, match="shows 'pie'; allowed: scenes, curves"):
        Figure("fig99", "pie", ())


@pytest.mark.parametrize("entry, message", [
    ({"shows": "curves", "scene": "statue"}, r"config figures.fig17: fig03 shows curves of statue too; "
                                             r"allowed: one such figure"),
    ({"shows": "learners"}, r"config figures.fig17: fig15 shows learners too"),
    ({"shows": "convergence", "scene": "statue"}, r"config figures.fig17: fig11 shows convergence too"),
    ({"shows": "curves"}, r"config figures.fig17: a curves figure names its scene; allowed: scene"),
    ({"shows": "maps", "scene": "statue"}, r"a maps figure shows every scene; allowed: no scene \(it has 'statue'\)"),
    ({"shows": "curves", "scene": "kitchen"}, r"config figures.fig17: scene 'kitchen' has no entry in scene_settings"),
])
def test_a_figure_entry_that_does_not_fit_names_itself(entry, message):
    """A second figure of what another shows, a scene missing or misplaced, or unknown.
    Caught: the duplicate check keyed on the figure's name (the three duplicates then
    passed the check)."""
    with pytest.raises(ValueError, match=message):
        catalogue_of(config_for("smoke", figures={**CONFIG["figures"], "fig17": entry}))


def test_budget_check_is_configurations_own():
    bad = {**CONFIG["budgets"]["smoke"], "spp": 8}
    with pytest.raises(ValueError, match="budgets.smoke: the total budget N = 8 must be at least the learning budget"):
        budget_of("smoke", bad)
    comparison = CONFIG["budgets"]["default"]["learner_comparison"]
    bad = {**CONFIG["budgets"]["default"], "learner_comparison": {
        **comparison, "ceiling": {"learn_spp": 4096, "iterations": 6}}}
    with pytest.raises(ValueError, match=r"M\*K = 4096\*6 = 24576.*learner_comparison.ceiling"):
        budget_of("default", bad)
    for name in CONFIG["budgets"]:
        budget_of(name)
    with pytest.raises(ValueError, match=r"budgets.smoke.stride: must divide the film's width and height \(64x64\), got 3"):
        budget_of("smoke", {**CONFIG["budgets"]["smoke"], "stride": 3})
    study = CONFIG["budgets"]["smoke"]["film_study"]
    with pytest.raises(ValueError, match="budgets.smoke.film_study.films: 40 is not a multiple of the lattice 16"):
        budget_of("smoke", {**CONFIG["budgets"]["smoke"], "film_study": {**study, "films": [16, 40]}})


def test_default_budget_keeps_the_learning_to_a_quarter():
    budget = CONFIG["budgets"]["default"]
    M = budget_of("default").shown_M("cornell-box")
    assert M == 128 and 128 in budget["learn_spp"] and 32 in budget["learn_spp"]
    assert max(budget["learn_spp"]) * max(budget["iterations"]) <= budget["spp"] / 4
    assert len(budget["seeds"]["render"]) >= 3 and len(CONFIG["budgets"]["smoke"]["seeds"]["render"]) == 1
