# Configuration checks, paths and input functions shared by every rule file. What is
# rendered, timed and drawn (render names, seeds, the figure catalogue, which series
# render together) is localbalance.pipeline.catalogue's plan.

import functools
import os
import shlex
import sys

from snakemake.utils import min_version, validate
from snakemake_interface_executor_plugins.settings import DeploymentMethod

from localbalance.pipeline import catalogue
from localbalance.pipeline import provenance
from localbalance.files.materials import DEFAULT_PATH
from localbalance.vocabulary import FIGURE_KINDS

min_version("9.0")

validate(config, "../schemas/config.schema.yaml")
catalogue.check_config(config)

BUDGET_NAME = config["budget"]
BUDGET = config["budgets"][BUDGET_NAME]
PLAN = catalogue.plan(config)  # once per DAG build
CATALOGUE = PLAN.figures
SCENES = config["scenes"]
# the timing stage times the first seed's renders
TIMING_SEED = BUDGET["seeds"]["render"][0]


def render_threads(wildcards):
    """Threads of a render, batch or ground-truth job (config render_threads); a function,
    as workflow.cores is known only once the jobs are scheduled."""
    return (
        workflow.cores
        if config["render_threads"] == "all"
        else config["render_threads"]
    )


RESULTS = f"results/{BUDGET_NAME}"
FIGURES = f"figures/{BUDGET_NAME}"
LOGS = f"logs/{BUDGET_NAME}"
# Every rule's software: with --use-conda, the environment of environment.yml (whose
# python runs the CLI); else Snakemake's own interpreter, so that `.venv/bin/snakemake`
# works without an activated environment (nothing needs `localbalance` on PATH).
CONDA = "../../environment.yml"
if DeploymentMethod.CONDA in workflow.deployment_settings.deployment_method:
    LOCALBALANCE = "python -m localbalance"
else:
    LOCALBALANCE = f"{shlex.quote(sys.executable)} -m localbalance"
STAMPS = ".snakemake/localbalance-stamps"
SCRIPTS = f"{workflow.current_basedir}/../scripts"
# Table 1, package data: relative to the working directory where the package lies in it
# (an editable install), so that the input's name does not depend on where the tree is
MATERIALS = str(DEFAULT_PATH)
if not os.path.relpath(MATERIALS).startswith(".."):
    MATERIALS = os.path.relpath(MATERIALS)


@functools.cache
def code(*entries):
    """Content stamps of the package modules a job runs (its script's or module's imports);
    once per DAG build, as every job of a rule asks for the same."""
    return provenance.stamps(
        STAMPS, *(f"{SCRIPTS}/{e}" if e.endswith(".py") else e for e in entries)
    )


def groundtruth(scene, illumination="global", film=None):
    """Folder of a scene's ground truth: illumination 'direct' (max_depth 2) or 'global',
    on the budget's lattice, or (``film``) on the film study's lattice of an F^2 film.
    """
    if film is not None:
        return f"{RESULTS}/groundtruth/{scene}/f{film}/{illumination}"
    return f"{RESULTS}/groundtruth/{scene}/{illumination}"


def timing_folder(scene):
    """The timing stage's folder of one scene (one job's output)."""
    return f"{RESULTS}/timing/{scene}"


def timing_file(scene, reference):
    """The timing stage's JSON (localbalance time) of the renders timed against ``reference``."""
    return f"{timing_folder(scene)}/{reference}.json"


def measured_rows(fig):
    """Per (scene, render, seed): the folders of the render, its reference, every render of
    the equal weights pooled for its weights' ε_rel, its ground truth, and the timing (JSON
    and the folder it timed) where the timing stage times the render.
    """
    if fig == "validation":
        triples = PLAN.renders
    else:
        triples = [
            (scene, seed, name)
            for scene, name in CATALOGUE[fig].rows()
            for seed in PLAN.seeds(scene, name)
        ]
    rows = []
    for scene, seed, name in triples:
        timed = PLAN.timing_of(scene, name) if fig != "validation" else None
        rows.append(
            {
                "scene": scene,
                "name": name,
                "seed": seed,
                "render": PLAN.render_folder(RESULTS, scene, seed, name),
                "reference": PLAN.render_folder(
                    RESULTS, scene, seed, catalogue.parse(name).reference
                ),
                "equal_weights": [
                    PLAN.render_folder(RESULTS, scene, seed, ref)
                    for ref in PLAN.equal_weights(scene, seed, name)
                ],
                "groundtruth": groundtruth(scene, film=catalogue.parse(name).film),
                "timing": timed and timing_file(scene, timed),
                "timed_folder": timed
                and PLAN.render_folder(RESULTS, scene, TIMING_SEED, name),
            }
        )
    return rows


def measured_jobs(fig):
    """The job folders, ground truths and timings that a table reads."""
    inputs = {}
    for row in measured_rows(fig):
        pooled = PLAN.equal_weights(row["scene"], row["seed"], row["name"])
        for name in [row["name"], catalogue.parse(row["name"]).reference, *pooled]:
            inputs.setdefault(
                PLAN.job_folder(RESULTS, row["scene"], row["seed"], name), None
            )
        inputs.setdefault(row["groundtruth"], None)
        if row["timing"]:
            inputs.setdefault(timing_folder(row["scene"]), None)
    return list(inputs)


def shown(fig):
    """{scene/name: folder of the first seed} of the renders a figure draws."""
    return {
        f"{scene}/{name}": PLAN.render_folder(
            RESULTS, scene, PLAN.seeds(scene, name)[0], name
        )
        for scene, name in CATALOGUE[fig].rows()
    }


def shown_jobs(fig):
    """The job folders of the renders a figure draws."""
    folders = {}
    for scene, name in CATALOGUE[fig].rows():
        seed = PLAN.seeds(scene, name)[0]
        folders.setdefault(PLAN.job_folder(RESULTS, scene, seed, name), None)
    return list(folders)


def figure_stem(fig):
    """Path of a figure's files without extension, figures/BUDGET/figNN_slug."""
    return f"{FIGURES}/{CATALOGUE[fig].stem}"


def figure_files(fig):
    """The files of one figure's target (drawing, data table, GIF)."""
    stem = figure_stem(fig)
    files = [f"{stem}.pdf", f"{stem}.png"]
    if CATALOGUE[fig].renders:
        files += [f"{stem}.csv", f"{stem}.md", f"{stem}.tex"]
    if CATALOGUE[fig].kind == "convergence":
        files.append(f"{stem}.gif")
    return files


def table_files():
    """Every table: Table 1, the validation of every render, each figure's data table."""
    stems = [f"{FIGURES}/table01_materials", f"{FIGURES}/validation"]
    stems += [figure_stem(fig) for fig, entry in CATALOGUE.items() if entry.renders]
    return [f"{stem}{ext}" for stem in stems for ext in (".csv", ".md", ".tex")]


def benchmark(rule, *wildcards):
    """The Snakemake benchmark file of one job, benchmarks/RULE/...: benchmarks/pipeline.py
    sums them per rule."""
    if not wildcards:
        return f"{RESULTS}/benchmarks/{rule}.tsv"
    return (
        os.path.join(f"{RESULTS}/benchmarks/{rule}", *(f"{{{w}}}" for w in wildcards))
        + ".tsv"
    )


def batch_series(w):
    """`--series OUT OPTIONS` of every series of one batch job (of the wildcards alone, so
    that Snakemake records it and reruns the batch when a series' options change)."""
    seed = int(w.seed)
    series = PLAN.batches[w.scene, seed, w.group]
    folder = PLAN.job_folder(RESULTS, w.scene, seed, series[0])
    return " ".join(
        shlex.join(
            [
                "--series",
                catalogue.series_out(f"{folder}/{s}", s),
                shlex.join(PLAN.cli_arguments(s)),
            ]
        )
        for s in series
    )


def timing_runs(w):
    """The `localbalance time` commands of one scene, one per reference, joined by &&
    (each on the job's threads, $THREADS of its shell command; of the wildcards alone, so
    that Snakemake records them)."""
    timing = BUDGET["timing"]
    runs = []
    for (scene, reference), names in PLAN.timings.items():
        if scene != w.scene:
            continue
        folders = [PLAN.render_folder(RESULTS, scene, TIMING_SEED, n) for n in names]
        args = ["time", *folders, "--rounds", str(timing["rounds"])]
        if "render_spp" in timing:
            args += ["--render-spp", str(timing["render_spp"])]
        args += ["--out", timing_file(scene, reference)]
        runs.append(f"{LOCALBALANCE} {shlex.join(args)} --threads $THREADS")
    return " && ".join(runs)


def timed_jobs(w):
    """The job folders of the renders one scene's timing job times."""
    names = [n for (s, _), ns in PLAN.timings.items() if s == w.scene for n in ns]
    return list(
        dict.fromkeys(PLAN.job_folder(RESULTS, w.scene, TIMING_SEED, n) for n in names)
    )
