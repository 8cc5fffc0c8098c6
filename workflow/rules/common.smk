# Configuration checks, paths and input functions shared by every rule file. What is
# rendered, timed and drawn (render names, seeds, the figure catalogue, which series
# render together) is localbalance.pipeline.plan's (render names: pipeline.names).

import functools
import os
import re
import shlex
import sys

from snakemake.utils import min_version, validate
from snakemake_interface_executor_plugins.settings import DeploymentMethod

from localbalance.pipeline.names import SERIES_NAME, series_out
from localbalance.pipeline.catalogue import BATCH_GROUPS
from localbalance.pipeline import layout
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline import provenance
from localbalance.files.materials import DEFAULT_PATH
from localbalance.vocabulary import ILLUMINATIONS

min_version("9.0")

validate(config, "../schemas/config.schema.yaml")
PLAN = build_plan(config)  # checks the configuration; the one plan of the DAG build

# the configuration by name (localbalance.pipeline.settings.Settings; its budget a Budget)
SETTINGS = PLAN.settings
BUDGET_NAME = SETTINGS.budget_name
BUDGET = SETTINGS.budget
CATALOGUE = PLAN.figures
SCENES = SETTINGS.scenes


def render_threads(wildcards):
    """Threads of a render, batch or ground-truth job (config render_threads); a function,
    as workflow.cores is known only once the jobs are scheduled."""
    return (
        workflow.cores if SETTINGS.render_threads == "all" else SETTINGS.render_threads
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


def groundtruth(scene, illumination="global", film=None, display=False):
    """Folder of a scene's ground truth (layout.groundtruth_folder)."""
    return layout.groundtruth_folder(PLAN, RESULTS, scene, illumination, film, display)


def timing_file(scene, unit):
    """The timing stage's JSON of one unit of a scene's timed renders."""
    return layout.timing_file(RESULTS, scene, unit)


def shown(fig):
    """{scene/name: folder of the first seed} of the renders a figure measures."""
    return {
        f"{scene}/{name}": PLAN.render_folder(
            RESULTS, scene, PLAN.seeds(scene, name)[0], name
        )
        for scene, name in CATALOGUE[fig].rows()
    }


def shown_jobs(fig):
    """The job folders of the renders a figure measures, on their first seed."""
    folders = {}
    for scene, name in CATALOGUE[fig].rows():
        seed = PLAN.seeds(scene, name)[0]
        folders.setdefault(PLAN.job_folder(RESULTS, scene, seed, name), None)
    return list(folders)


def pictures(fig):
    """{scene/name: display folder} of the renders whose images or weight maps a figure draws."""
    return {
        f"{scene}/{name}": PLAN.display_folder(RESULTS, scene, name)
        for scene, names in CATALOGUE[fig].display.items()
        for name in names
    }


def picture_jobs(fig):
    """The job folders of the renders a figure draws (the display's)."""
    return list(
        dict.fromkeys(
            PLAN.display_job_folder(RESULTS, scene, name)
            for scene, names in CATALOGUE[fig].display.items()
            for name in names
        )
    )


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
    stems += [f"{FIGURES}/validation_display"] if PLAN.display_jobs else []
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


def series_spec(w):
    """What one series renders (a RenderSpec): the measurement's (tree renders) or the
    display lattice's (tree display)."""
    if w.tree == "display":
        return PLAN.display_spec(w.series)
    return PLAN.render_spec(w.series)


def series_arguments(w):
    """The `localbalance render` options of one series (of the wildcards alone)."""
    return shlex.join(series_spec(w).argv())


def batch_series(w):
    """`--series OUT SPEC` of every series of one batch job, SPEC its RenderSpec as JSON (of
    the wildcards alone, so that Snakemake records it and reruns the batch when a series
    changes)."""
    seed = int(w.seed)
    folder = f"{RESULTS}/{w.tree}/{w.scene}/seed{seed}/{w.group}"
    if w.tree == "display":
        series, spec = PLAN.display_batches[w.scene, w.group], PLAN.display_spec
    else:
        series, spec = PLAN.batches[w.scene, seed, w.group], PLAN.render_spec
    return " ".join(
        shlex.join(["--series", series_out(f"{folder}/{s}", s), spec(s).to_json()])
        for s in series
    )


def timing_run(w):
    """The `localbalance time` arguments of one timing unit, but --threads (of the wildcards
    alone, so that Snakemake records them)."""
    timing = BUDGET.timing
    names = PLAN.timings[w.scene, w.unit]
    folders = [PLAN.render_folder(RESULTS, w.scene, PLAN.timing_seed, n) for n in names]
    args = ["--rounds", str(timing.rounds)]
    for value, option in (
        (timing.render_spp, "--render-spp"),
        (timing.max_rounds, "--max-rounds"),
        (timing.target_se, "--target-se"),
    ):
        if value is not None:
            args += [option, str(value)]
    return shlex.join([*folders, *args])


def timed_jobs(w):
    """The job folders of the renders one timing job times."""
    return list(
        dict.fromkeys(
            PLAN.job_folder(RESULTS, w.scene, PLAN.timing_seed, n)
            for n in PLAN.timings[w.scene, w.unit]
        )
    )
