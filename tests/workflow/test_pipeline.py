"""The Snakemake pipeline: dry runs of every sample budget, lint and format, bad input, the
SLURM profile, reruns after edits of the package, and the smoke budget end to end (the
tests of CI).

The smoke DAG runs once per session in a copy of the workflow (Snakefile,
environment.yml, workflow/, config/, profiles/; src/ and scenes/ linked), so the checkout's results/ stay untouched;
the tests of targets and reruns reuse it (the `smoke` fixture of conftest.py, which
tests/claims/ shares).
"""

from __future__ import annotations

import copy
import csv
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import update_config, validate

from localbalance.pipeline.names import parse

from localbalance.pipeline.catalogue import BATCH_GROUPS
from localbalance.pipeline.plan import Plan, build_plan
from localbalance.pipeline.settings import read_config
from localbalance.figures.kinds import FIGURE_KINDS
from snakemake_run import copy_workflow, planned, snakemake

ROOT = Path(__file__).resolve().parents[2]
BUDGETS = ("smoke", "default", "paper")
CONFIG = read_config()
PLANS = {budget: build_plan({**CONFIG, "budget": budget}) for budget in BUDGETS}
SMOKE = PLANS["smoke"]
TIMING_SEED = CONFIG["budgets"]["smoke"]["seeds"]["render"][0]
RENDERS = {"render", "render_batch", "groundtruth", "groundtruth_film", "timing"}  # the jobs of the CLI
# every figure of the smoke budget, from the catalogue of the configured scenes
FIGURE_FILES = tuple(f.stem for f in SMOKE.figures.values())


def planned_outputs(workdir: Path, *args: str) -> dict[str, list[str]]:
    """rule -> the output files of its jobs, from `snakemake --summary` (no job runs)."""
    text = snakemake(workdir, "--summary", *args).stdout
    table = text[text.index("output_file\t"):].splitlines()[1:]
    out: dict[str, list[str]] = {}
    for line in table:
        path, _, rule, *_ = line.split("\t")
        out.setdefault(rule, []).append(path)
    return out


def expected_jobs(plan: Plan) -> dict[str, int]:
    """The job count of every rule of `figures`, from the catalogue's plan (the claims: one
    job for their quantities, one for their table)."""
    figs = plan.figures.values()
    display = plan.display is not None
    jobs = {"render": len(plan.jobs) + len(plan.display_jobs),
            "render_batch": len(plan.batches) + len(plan.display_batches), "timing": len(plan.timings),
            "groundtruth": 2 * len(plan.settings.scenes) * (1 + display),
            "groundtruth_film": len(plan.film_groundtruths),
            "material_ids": 1, "table01": 1, "validate": 1, "validate_display": int(display),
            "figure_table": sum(1 for f in figs if f.renders), "figures": 1,
            "claim_quantities": 1, "claim_table": 1}
    for kind in FIGURE_KINDS:
        jobs[f"plot_{kind}"] = sum(1 for f in figs if f.kind == kind)
    return {rule: n for rule, n in jobs.items() if n}


@pytest.fixture(scope="session")
def workdir(tmp_path_factory) -> Path:
    """A copy of the workflow with no results."""
    return copy_workflow(tmp_path_factory.mktemp("pipeline") / "wf")


# --- dry runs, lint, format -------------------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("budget", BUDGETS)
def test_dry_run_resolves_the_whole_dag(workdir, budget):
    """Every job the catalogue plans, and every render folder: each series alone or in its
    batch. Caught: Plan.jobs listing the batched series too (the render jobs then counted
    twice)."""
    plan = PLANS[budget]
    proc = snakemake(workdir, "-n", "figures", "--config", f"budget={budget}")
    assert planned(proc) == expected_jobs(plan)
    results = f"results/{budget}"
    outputs = planned_outputs(workdir, "figures", "--config", f"budget={budget}")
    seed = plan.display_seed
    assert sorted(outputs["render"]) == sorted(
        [plan.job_folder(results, sc, seed, s) for sc, seed, s in plan.jobs]
        + [plan.display_job_folder(results, sc, s) for sc, s in plan.display_jobs])
    assert sorted(outputs["render_batch"]) == sorted(
        [f"{results}/renders/{sc}/seed{seed}/{group}" for sc, seed, group in plan.batches]
        + [f"{results}/display/{sc}/seed{seed}/{group}" for sc, group in plan.display_batches])
    assert sorted(outputs["timing"]) == sorted(f"{results}/timing/{sc}/{unit}.json" for sc, unit in plan.timings)
    assert not (workdir / "results").exists()


# Snakemake's own CLI in this process, with the plan's and the figure catalogue's
# constructions counted: what one DAG build makes of them
COUNT_PLANS = """
import json, sys
from localbalance.pipeline import plan
counts = {"Plan": 0, "figures": 0}
init, figures = plan.Plan.__init__, plan.figures
def counted_init(self, *args):
    counts["Plan"] += 1
    init(self, *args)
def counted_figures(*args):
    counts["figures"] += 1
    return figures(*args)
plan.Plan.__init__, plan.figures = counted_init, counted_figures
from snakemake.cli import main
sys.argv = ["snakemake", "-n", "-q", "--config", "budget=smoke"]
try:
    main()
except SystemExit as e:
    print(json.dumps({**counts, "status": e.code}))
"""


def test_one_dag_build_builds_the_plan_once(workdir):
    """A DAG build (a dry run of every figure and claim) constructs the plan and its figure
    catalogue once: common.smk's PLAN, which the claims' rules are handed.
    Caught: claims.quantity_plan building its own plan from the configuration (2 plans, as
    before it took PLAN), and resolve building its own catalogue (2 catalogues)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(workdir / "src"), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-c", COUNT_PLANS], cwd=workdir, env=env, capture_output=True,
                          text=True, timeout=300)
    counts = json.loads(proc.stdout.strip().splitlines()[-1])
    assert counts == {"Plan": 1, "figures": 1, "status": 0}, (counts, proc.stderr[-2000:])


def figure_needs(plan: Plan, fig: str, results: str) -> dict[str, set[str]]:
    """rule -> the outputs of the render, ground-truth and timing jobs that one figure needs,
    from what it shows: every seed of each render it measures and of its reference, the
    display renders it draws, its scenes' ground truths (Fig. 1: the display's), and timing
    jobs whose renders it all shows timed."""
    f = plan.figures[fig]
    folders = {plan.job_folder(results, scene, seed, n) for scene, name in f.rows()
               for n in (name, parse(name).reference) for seed in plan.seeds(scene, n)}
    folders |= {plan.display_job_folder(results, scene, name) for scene, names in f.display.items()
                for name in names}
    needs = {"render": {p for p in folders if not p.endswith(BATCH_GROUPS)},
             "render_batch": {p for p in folders if p.endswith(BATCH_GROUPS)},
             "groundtruth": {f"{results}/groundtruth/{s}/global" for s in f.renders},
             "groundtruth_film": {f"{results}/groundtruth/{s}/f{parse(n).film}/global"
                                  for s, names in f.films.items() for n in names if parse(n).film}}
    if f.kind == "scenes":
        lattice = "display/" if plan.display else ""
        needs["groundtruth"] = {f"{results}/groundtruth/{s}/{lattice}{i}" for s in f.scenes
                                for i in ("direct", "global")}
    needs["timing"] = set()
    for (scene, unit), names in plan.timings.items():
        if set(names) <= set(f.timed.get(scene, ())):
            needs["timing"].add(f"{results}/timing/{scene}/{unit}.json")
    return {rule: paths for rule, paths in needs.items() if paths}


@pytest.mark.slow
@pytest.mark.parametrize("fig", SMOKE.figures)
def test_one_figure_plans_only_what_it_shows(workdir, fig):
    """`snakemake figNN` plans the renders the figure measures and draws, with their
    references, ground truths and timings, and no other figure's; each of its timed renders
    in one of them. Caught: the timing split per reference alone (fig06 then timed fig02's
    curves, and planned their renders) and the equal-weight pool of every reference of the
    seed (fig06 then planned the learners' batches)."""
    outputs = planned_outputs(workdir, fig, "--config", "budget=smoke")
    got = {rule: set(paths) for rule, paths in outputs.items() if rule in RENDERS}
    assert got == figure_needs(SMOKE, fig, "results/smoke")
    f = SMOKE.figures[fig]
    timed = {(s, n) for s, unit in SMOKE.timing_units(fig) for n in SMOKE.timings[s, unit]}
    assert {(s, n) for s, names in f.timed.items() for n in names} == timed


@pytest.mark.slow
def test_tables_target_draws_nothing(workdir):
    jobs = planned(snakemake(workdir, "-n", "tables", "--config", "budget=smoke"))
    expected = expected_jobs(SMOKE)
    assert jobs["figure_table"] == expected["figure_table"] and jobs["validate"] == 1 and jobs["table01"] == 1
    assert not any(rule.startswith("plot_") for rule in jobs)


@pytest.mark.slow
def test_a_subset_of_scenes_plans_only_their_figures(workdir, tmp_path):
    path = tmp_path / "subset.yaml"
    convergence = {"fig11": {"shows": "convergence", "scene": "statue"}}
    path.write_text(yaml.safe_dump({"budget": "smoke", "scenes": ["statue"], "figures": convergence}))
    proc = snakemake(workdir, "-n", "figures", "--configfile", str(path))
    jobs = planned(proc)
    plan = build_plan({**CONFIG, "budget": "smoke", "scenes": ["statue"], "figures": {**CONFIG["figures"], **convergence}})
    assert jobs == expected_jobs(plan) and jobs["groundtruth"] == 2 * 2   # and the display's
    assert jobs["plot_curves"] == 1 and jobs["plot_comparison"] == 1
    assert "fig07_renders_statue" in proc.stdout and "cornell" not in proc.stdout


def test_paper_budget_has_the_supplementals_counts():
    prof = yaml.safe_load((ROOT / "config/config.yaml").read_text())["budgets"]["paper"]
    assert prof["spp"] == 32768
    assert prof["shown_learn_spp"] == {"default": 128, "bathroom": 512}
    assert prof["iterations"] == list(range(1, 17))
    assert prof["shown_iterations"] == [1, 8, 16] and len(prof["learn_spp"]) > 1


@pytest.mark.slow
def test_lint_reports_nothing(workdir):
    proc = snakemake(workdir, "--lint", "--config", "budget=smoke")
    out = proc.stdout + proc.stderr
    assert "Congratulations, your workflow is in a good condition!" in out


def test_snakefmt_clean():
    snakefmt = shutil.which("snakefmt", path=os.path.dirname(sys.executable)) or shutil.which("snakefmt")
    if snakefmt is None:
        pytest.skip("snakefmt not installed")
    proc = subprocess.run([snakefmt, "--check", "Snakefile", "workflow/"], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.slow
def test_slurm_profile_resolves_every_job(workdir):
    local = planned(snakemake(workdir, "-n", "figures", "--config", "budget=paper"))
    proc = snakemake(workdir, "-n", "-p", "figures", "--workflow-profile", "profiles/slurm",
                     "--config", "budget=paper", "--cores", "16")
    assert planned(proc) == local
    text = proc.stdout + proc.stderr
    renders = re.findall(r"localbalance (?:render|batch|groundtruth) .*", text)
    assert len(renders) == sum(local[rule] for rule in RENDERS - {"timing"})
    assert all("--variant cuda_ad_rgb --threads 4 " in c for c in renders)
    # a timing job runs `localbalance time` once, for its unit, on its threads
    times = re.findall(r"localbalance time .*", text)
    assert len(times) == len(PLANS["paper"].timings) == local["timing"]
    assert all("--threads 4 " in c for c in times)
    profile = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    assert profile["executor"] == "slurm"
    for rule in RENDERS:
        assert profile["set-resources"][rule]["gpu"] == 1


# --- bad input: stops before any job, naming the key and what it allows -------------------

BAD = {
    "unknown budget": ({"budget": "huge"}, ["budget", "'smoke'", "'paper'"]),
    "unknown scene": ({"scenes": ["kitchen"]}, ["scenes", "kitchen", "'cornell-box'"]),
    "negative spp": ({"budgets": {"smoke": {"spp": -4}}}, ["spp", "minimum of"]),
    "odd spp": ({"budgets": {"smoke": {"spp": 63}}}, ["spp", "multiple of 2"]),
    "non-integer spp": ({"budgets": {"smoke": {"spp": 12.5}}}, ["spp", "'integer'"]),
    "M*K above N": ({"budgets": {"smoke": {"spp": 8}}}, ["budgets.smoke", "M*K", "spp"]),
    "misspelt key": ({"budgets": {"smoke": {"sampels": 4}}}, ["sampels", "not allowed"]),
    "misspelt top key": ({"exposur": {"statue": 1}}, ["exposur", "not allowed"]),
    "alpha0 outside the clamp": ({"budgets": {"smoke": {"alpha0": [0.5, 0.95]}}},
                                 ["budgets.smoke.alpha0", "0.95", "at least 0.1"]),
    "alpha0 without the reference": ({"budgets": {"smoke": {"alpha0": [0.1, 0.9]}}},
                                     ["alpha0", "[0.1, 0.9]", "does not contain items"]),
    "a second figure of statue's curves": ({"figures": {"fig17": {"shows": "curves", "scene": "statue"}}},
                                           ["figures.fig17", "fig03", "allowed"]),
    "stride not a divisor": ({"budgets": {"smoke": {"stride": 3}}}, ["budgets.smoke.stride", "got 3", "divisor"]),
    "zero stride": ({"budgets": {"smoke": {"stride": 0}}}, ["stride", "minimum of 1"]),
    "film off the lattice": ({"budgets": {"smoke": {"film_study": {"lattice": 16, "films": [24], "iterations": 2}}}},
                             ["budgets.smoke.film_study.films", "24", "lattice 16"]),
    "one timing round": ({"budgets": {"smoke": {"timing": {"rounds": 1}}}}, ["rounds", "minimum of 2"]),
    "misspelt timing key": ({"budgets": {"smoke": {"timing": {"rounds": 2, "render_sp": 8}}}},
                            ["render_sp", "not allowed"]),
    "fewer most rounds than rounds": ({"budgets": {"smoke": {"timing": {"rounds": 5, "max_rounds": 3}}}},
                                      ["budgets.smoke.timing.max_rounds", "at least rounds (5)", "got 3"]),
    "a target SE of 0": ({"budgets": {"smoke": {"timing": {"target_se": 0}}}}, ["target_se", "0"]),
}


def _checked(override: dict) -> None:
    """The checks the workflow runs on a configuration before any job (common.smk): the
    schema's, then the catalogue's; in this process."""
    config = copy.deepcopy(CONFIG)
    update_config(config, {"budget": "smoke", **override})
    validate(config, str(ROOT / "workflow/schemas/config.schema.yaml"))
    build_plan(config)


@pytest.mark.parametrize("case", BAD)
def test_bad_config_is_refused_naming_the_key(case):
    """Each bad configuration is refused by the checks the workflow runs before any job, in
    one line naming the key and what it allows. Caught: the stride's check left out of
    check_budget (a stride of 3 on a 64² film then passed)."""
    override, expected = BAD[case]
    with pytest.raises((WorkflowError, ValueError)) as error:
        _checked(override)
    for text in expected:
        assert text in str(error.value), (text, str(error.value))


@pytest.mark.slow
@pytest.mark.parametrize("case", ["odd spp", "M*K above N"])   # one of the schema, one of the catalogue
def test_bad_config_stops_before_any_job(workdir, tmp_path, case):
    override, expected = BAD[case]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"budget": "smoke", **override}))
    proc = snakemake(workdir, "figures", "--cores", "1", "--configfile", str(path), check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    for text in expected:
        assert text in message, (text, message[-2000:])
    assert not (workdir / "results").exists() and not (workdir / "figures").exists()


def test_a_plot_parameter_no_rule_provides_stops_the_dag_build(tmp_path):
    """A plot that names a parameter figures.smk does not provide stops the DAG build in
    one line naming the kind, the parameter and the parameters provided, before any job.
    Caught: a plot's parameter taken from figures.smk's table unchecked (a KeyError naming
    only the parameter)."""
    wd = copy_workflow(tmp_path / "wf", copy_src=True)
    plots = wd / "src/localbalance/figures/kinds/curves.py"
    text = plots.read_text()
    assert "def plot(inputs, outputs) -> None:" in text
    plots.write_text(text.replace("def plot(inputs, outputs) -> None:", "def plot(inputs, outputs, smoothing) -> None:"))
    proc = snakemake(wd, "-n", "--config", "budget=smoke", check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert "the plot of curves takes smoothing, which figures.smk does not provide; provided: shown, " in message, \
        message[-2000:]


# --- the smoke budget end to end -------------------------------------------------------

@pytest.mark.slow
def test_every_figure_is_a_valid_pdf_and_png(smoke):
    from PIL import Image

    folder = smoke / "figures/smoke"
    for stem in FIGURE_FILES:
        assert (folder / f"{stem}.pdf").read_bytes()[:5] == b"%PDF-", stem
        with Image.open(folder / f"{stem}.png") as im:
            im.verify()
            assert im.format == "PNG" and min(im.size) > 100, stem
    with Image.open(folder / "fig11_convergence.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == 3  # before iteration 1, after 1 and 2


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _number(text: str) -> float:
    return float(text)


@pytest.mark.slow
def test_every_table_has_its_rows(smoke):
    """Every figure's table has a row per render the catalogue says it shows, timed where
    the timing stage times it (ε_rel per sample over the time ratio) and saying "not timed"
    where not. Caught: a timed ε_rel multiplied by the time ratio instead of divided."""
    folder = smoke / "figures/smoke"
    assert len(_rows(folder / "table01_materials.csv")) == 13
    for fig in SMOKE.figures.values():
        if not fig.renders:
            continue
        rows = _rows(folder / f"{fig.stem}.csv")
        assert [(r["scene"], r["name"]) for r in rows] == fig.rows(), fig.name
        for r in rows:
            assert _number(r["V"]) > 0 and _number(r["V_image"]) > 0, (fig.name, r["name"])
            assert _number(r["rays_per_sample"]) > 0 and int(r["seeds"]) == len(SMOKE.seeds(r["scene"], r["name"]))
            assert int(r["film_resolution"]) // int(r["stride"]) == 16
            timed = SMOKE.timing_of(r["scene"], r["name"], fig.name) is not None
            assert (r["timed"] == "True") == timed, (fig.name, r["name"])
            if timed:
                assert _number(r["epsilon_rel"]) == pytest.approx(
                    _number(r["epsilon_rel_per_sample"]) / _number(r["time_ratio"]), rel=1e-9)
            else:
                assert r["epsilon_rel"] == r["time_ratio"] == ""
        md = (folder / f"{fig.stem}.md").read_text()
        assert md.count("\n| ") == len(rows) + 1  # header and rows; the caption is not a table row
        body = md.split("\n|---", 1)[1]   # the rows, after the header (the caption names "not timed" too)
        assert ("not timed" in body) == any(r["timed"] == "False" for r in rows)
        assert (folder / f"{fig.stem}.tex").read_text().count(r"\\") == len(rows) + 1
    refs = [r for r in _rows(folder / "fig10_bathroom_three_strategies.csv") if r["reference"] == "True"]
    assert [r["name"] for r in refs] == ["s3-none"] and float(refs[0]["epsilon_rel"]) == 1.0
    assert float(refs[0]["time_ratio"]) == 1.0
    learners = _rows(folder / "fig15_learners.csv")
    assert {r["learner"] for r in learners if r["reference"] != "True"} == set(CONFIG["learner_comparison"]["learners"])
    assert all(float(r["epsilon_rel_weights"]) > 0 for r in learners)


@pytest.mark.slow
def test_the_weights_are_measured_against_every_equal_weight_render_of_the_seed(smoke):
    """Per scene, seed, strategy count and film, every reference's weights' ε_rel times its
    own V is one number, the N-weighted mean V of them all (a reference's V_render is its
    V). Caught: the pool left out the references of another N."""
    groups: dict[tuple, list[dict]] = {}
    for r in _rows(smoke / "figures/smoke/validation.csv"):
        if r["learning"] == "none":
            groups.setdefault((r["scene"], r["seed"], r["strategies"], r["film_resolution"]), []).append(r)
    assert any(len({r["spp"] for r in refs}) > 1 for refs in groups.values())   # some pool several N
    for key, refs in groups.items():
        pooled = sum(int(r["spp"]) * float(r["V"]) for r in refs) / sum(int(r["spp"]) for r in refs)
        for r in refs:
            assert float(r["epsilon_rel_weights"]) * float(r["V"]) == pytest.approx(pooled, rel=1e-9), (key, r["name"])


@pytest.mark.slow
def test_pictures_and_numbers_are_one_configuration(smoke):
    """Each picture of Figs. 6-10, 12 and 15 (the folders its plot's log says it draws) is
    the configuration of the table row whose numbers it shows: strategies, mode, M, K, α₀,
    learner, objective, depth and film alike, on the display lattice (its stride, its N,
    the first seed), a finer one than the numbers'; Fig. 1 draws the display's ground
    truths; every display render agrees with its ground truth. Caught: the plot fed the
    measurement's folders (pictures of the 16² lattice)."""
    display = CONFIG["budgets"]["smoke"]["display"]
    drawn = 0
    for fig in SMOKE.figures.values():
        log = (smoke / f"logs/smoke/figures/{fig.stem}.log").read_text()
        pictures = dict(re.findall(r"^draws (\S+) from (\S+)$", log, re.M))
        if fig.kind == "scenes":
            assert re.findall(r"results/smoke/groundtruth/[^/]+/display/global", log), log
        if not fig.display:
            continue
        rows = {f"{r['scene']}/{r['name']}": r for r in _rows(smoke / f"figures/smoke/{fig.stem}.csv")}
        shown = {f"{s}/{n}" for s, names in fig.display.items() for n in names}
        assert shown <= set(pictures), (fig.name, shown - set(pictures))
        for key in shown:
            row, stats = rows[key], json.loads((smoke / pictures[key] / "stats.json").read_text())
            assert (len(stats["strategies"]), stats["learning"], stats["learn_spp"], stats["iterations"],
                    stats["weights0"][-1] if len(stats["strategies"]) == 2 else None,
                    stats["film_resolution"][0], stats["max_depth"]) == (
                int(row["strategies"]), row["learning"], int(row["learn_spp"]), int(row["iterations"]),
                float(row["alpha0"]) if row["strategies"] == "2" else None, int(row["film_resolution"]),
                CONFIG["budgets"]["smoke"]["max_depth"]), (fig.name, key)
            if row["learning"] != "none":
                assert (stats["learner"], stats["objective"]) == (row["learner"], row["objective"]), (fig.name, key)
            assert (stats["stride"], stats["spp"], stats["seed"]) == (
                display["stride"], display["spp"], CONFIG["budgets"]["smoke"]["seeds"]["render"][0])
            assert stats["stride"] < int(row["stride"])
            drawn += 1
    assert drawn > 0
    validation = _rows(smoke / "figures/smoke/validation_display.csv")
    assert sorted((r["scene"], r["name"]) for r in validation) == sorted(SMOKE.display_renders)
    assert all(r["valid"] == "True" and int(r["stride"]) == display["stride"] for r in validation)


@pytest.mark.slow
def test_every_render_agrees_with_the_ground_truth(smoke):
    """One validation row per render and seed the catalogue plans, each agreeing."""
    rows = _rows(smoke / "figures/smoke/validation.csv")
    assert sorted((r["scene"], int(r["seed"]), r["name"]) for r in rows) == sorted(SMOKE.renders)
    bad = [(r["scene"], r["name"], r["z"]) for r in rows if r["valid"] != "True"]
    assert not bad
    assert all(abs(float(r["z"])) < 4 for r in rows)


@pytest.mark.slow
def test_time_per_rule_of_the_last_run(smoke, tmp_path):
    """benchmarks/pipeline.py sums the benchmark files of the smoke run per rule: every job
    the catalogue plans, once (the run made them all). Caught: the rule read from a
    benchmark file's name instead of its first folder (every job then a rule of its own)."""
    out = tmp_path / "run.json"
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks/pipeline.py"), "--budget", "smoke",
                           "--workdir", str(smoke), "--all", "--json", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rules = json.loads(out.read_text())["rules"]
    expected = {rule: n for rule, n in expected_jobs(SMOKE).items() if rule != "figures"}
    assert {rule: r["jobs"] for rule, r in rules.items()} == expected
    assert all(r["seconds"] > 0 for r in rules.values())
    assert "total" in proc.stdout


@pytest.mark.slow
def test_second_run_has_nothing_to_do(smoke, workdir):
    for target in (["figures"], []):  # `figures` is the default target
        proc = snakemake(smoke, "-n", *target, "--config", "budget=smoke")
        assert "Nothing to be done" in proc.stdout + proc.stderr
    fresh = planned(snakemake(workdir, "-n", "--config", "budget=smoke"))
    assert fresh == planned(snakemake(workdir, "-n", "figures", "--config", "budget=smoke"))


@pytest.mark.slow
def test_single_figure_target_runs_only_its_own_jobs(smoke):
    for path in (smoke / "figures/smoke").glob("fig06_*"):
        path.unlink()
    jobs = planned(snakemake(smoke, "-n", "fig06", "--config", "budget=smoke"))
    assert jobs == {"figure_table": 1, "plot_comparison": 1, "fig06": 1}
    snakemake(smoke, "fig06", "--cores", "2", "--config", "budget=smoke")
    assert (smoke / "figures/smoke/fig06_renders_cornell_box.pdf").exists()
    snakemake(smoke, "claims", "--cores", "2", "--config", "budget=smoke")   # they read fig06's table


PLOTS = {f"plot_{f.kind}" for f in SMOKE.figures.values()}
CLAIMS = {"claim_quantities", "claim_table"}   # the claims read the renders, ids and tables
RERUNS = {  # edited module -> exactly the rules of the jobs that rerun (with `figures`)
    # a plot job's code: plot.py's and its own kind's module (figures.smk's plot_inputs)
    "figures/common": PLOTS,
    "figures/kinds/curves": {"plot_curves"},
    "figures/colormap": {"plot_colormap", "plot_comparison", "plot_convergence", "plot_learners"},
    # the registry: every plot (the plan, and so the claims, import no figure code)
    "figures/kinds/__init__": PLOTS,
    # the tables, and the kinds that draw from it besides (the table's plots rerun with their table)
    "measure/analysis": PLOTS - {"plot_scenes", "plot_colormap"}
    | {"figure_table", "validate", "validate_display", "claim_table"},
    # Table 1 (files/materials) is written by it, and the id maps import Table 1
    "files/tables": PLOTS | {"figure_table", "validate", "validate_display", "table01", "material_ids"} | CLAIMS,
    "files/matid": {"plot_scenes", "material_ids"} | CLAIMS,   # figures/kinds/scenes.py colours the material ids
    # the renders, and what reads them (the colour map reads none)
    "method/integrator": PLOTS - {"plot_colormap"} | RENDERS | {"figure_table", "validate", "validate_display"}
    | CLAIMS,
    # a package's __init__ runs before its modules
    "method/__init__": PLOTS - {"plot_colormap"} | RENDERS | {"figure_table", "validate", "validate_display"}
    | CLAIMS,
}


@pytest.mark.slow
@pytest.mark.parametrize("module", RERUNS)
def test_editing_a_module_reruns_exactly_what_imports_it(smoke, tmp_path, module):
    """A copy of the finished smoke run (modification times kept); one module of its package
    gains a line; the dry run plans the jobs whose code imports it and nothing else."""
    wd = tmp_path / "wf"
    shutil.copytree(smoke, wd, symlinks=True)
    source = wd / "src/localbalance" / f"{module}.py"
    source.write_text(source.read_text() + "\n# an edit\n")
    jobs = planned(snakemake(wd, "-n", "figures", "--config", "budget=smoke"))
    assert set(jobs) == RERUNS[module] | {"figures"}, jobs
    if "render" in jobs:
        expected = expected_jobs(SMOKE)
        assert {rule: jobs[rule] for rule in RENDERS} == {rule: expected[rule] for rule in RENDERS}


@pytest.mark.slow
def test_rewriting_a_module_with_its_own_content_reruns_nothing(smoke, tmp_path):
    """The same content in a newer file (the integrator's, which every render imports): its
    stamp keeps its time, and the dry run plans nothing (once for every module: the stamps
    do not depend on which module it is)."""
    wd = tmp_path / "wf"
    shutil.copytree(smoke, wd, symlinks=True)
    source = wd / "src/localbalance/method/integrator.py"
    source.write_text(source.read_text())
    assert "Nothing to be done" in snakemake(wd, "-n", "figures", "--config", "budget=smoke").stdout


@pytest.mark.slow
def test_spp_change_reruns_the_renders(smoke, tmp_path):
    """fig06 at another N: its series and its timing, not the ground truth nor its
    pictures (the display lattice has its own N)."""
    path = tmp_path / "spp.yaml"
    path.write_text(yaml.safe_dump({"budget": "smoke", "budgets": {"smoke": {"spp": 96}}}))
    jobs = planned(snakemake(smoke, "-n", "fig06", "--configfile", str(path)))
    plan = SMOKE
    rows = plan.figures["fig06"].rows()
    shown = {plan.job_folder("R", s, seed, n) for s, n in rows for seed in plan.seeds(s, n)}
    assert jobs["render"] == len(shown) and "render_batch" not in jobs
    assert jobs["timing"] == len(plan.timing_units("fig06"))
    assert not {"groundtruth", "groundtruth_film"} & set(jobs)


@pytest.mark.slow
def test_failed_render_leaves_no_output(tmp_path):
    """A scene that Mitsuba cannot load: the render job and the batch job fail, and neither
    leaves its folder (nor a part of it) behind."""
    wd = copy_workflow(tmp_path / "wf")
    (wd / "scenes").unlink()
    broken = wd / "scenes/broken/scene.xml"
    broken.parent.mkdir(parents=True)
    broken.write_text((ROOT / "scenes/cornell-box/scene.xml").read_text().replace(
        '<film type="hdrfilm">', '<film type="no-such-film">'))
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump({"budget": "smoke", "scenes": ["broken"], "scene_settings": {"broken": {}},
                                    "figures": {"fig02": {"shows": "curves", "scene": "broken"},
                                                "fig11": {"shows": "convergence", "scene": "broken"}}}))
    for target in ("results/smoke/renders/broken/seed1/s2-none", "results/smoke/renders/broken/seed1/learners"):
        proc = snakemake(wd, target, "--cores", "2", "--configfile", str(path), check=False)
        assert proc.returncode != 0 and "no-such-film" in (wd / "logs" / target.replace("results/", "", 1)).with_suffix(
            ".log").read_text()
        parent = (wd / target).parent
        assert not (wd / target).exists()
        assert not parent.exists() or not any(p.name.startswith(".") for p in parent.iterdir())


@pytest.mark.slow
def test_report_has_every_figure_and_table(smoke):
    snakemake(smoke, "--report", "report.html", "--config", "budget=smoke")
    html = (smoke / "report.html").read_text()
    for stem in FIGURE_FILES:
        assert f"{stem}.png" in html, stem
    for name in ("fig11_convergence.gif", "table01_materials.csv", "validation.csv",
                 "fig06_renders_cornell_box.csv"):
        assert name in html, name
