"""The Snakemake pipeline: dry runs of every sample budget, lint and format, bad input, the
SLURM profile, reruns after edits of the package, and the smoke budget end to end (the
tests of CI).

The smoke DAG runs once per session in a copy of the workflow (Snakefile,
environment.yml, workflow/, config/, profiles/; src/ and scenes/ linked), so the checkout's results/ stay untouched;
the tests of targets and reruns reuse it (the `smoke` fixture of conftest.py, which
tests/test_claims.py shares).
"""

from __future__ import annotations

import csv
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from localbalance.pipeline import catalogue

ROOT = Path(__file__).resolve().parents[1]
BUDGETS = ("smoke", "default", "paper")
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())
# every figure of the smoke budget, from the catalogue of the configured scenes
FIGURE_FILES = tuple(f.stem for f in catalogue.figures({**CONFIG, "budget": "smoke"}).values())


def _copy_workflow(dest: Path, copy_src: bool = False) -> Path:
    """The workflow's files copied into ``dest``; scenes/ (and src/, unless ``copy_src``) linked."""
    dest.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "environment.yml"):
        shutil.copy(ROOT / name, dest)
    for folder in ("workflow", "config", "profiles") + (("src",) if copy_src else ()):
        shutil.copytree(ROOT / folder, dest / folder, ignore=shutil.ignore_patterns("__pycache__"))
    for folder in ("scenes",) + (() if copy_src else ("src",)):
        (dest / folder).symlink_to(ROOT / folder)
    return dest


def snakemake(workdir: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Run snakemake in ``workdir`` with the package of ``workdir/src``; as `.venv/bin/snakemake`
    does, without the environment's bin folder on PATH (the rules run the CLI through
    Snakemake's own interpreter)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(workdir / "src"), env.get("PYTHONPATH", "")])
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                  if p != os.path.dirname(sys.executable))
    proc = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=workdir, env=env,
                          capture_output=True, text=True, timeout=600)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def planned(proc: subprocess.CompletedProcess) -> dict[str, int]:
    """The job counts of a dry run's 'Job stats' table ({} when nothing is to be done)."""
    text = proc.stdout + proc.stderr
    if "Job stats:" not in text:
        return {}
    table = text.split("Job stats:", 1)[1].splitlines()[3:]
    jobs = {}
    for line in table:
        m = re.fullmatch(r"\s*(\S+)\s+(\d+)\s*", line)
        if not m:
            break
        jobs[m[1]] = int(m[2])
    jobs.pop("total", None)
    return jobs


@pytest.fixture(scope="session")
def workdir(tmp_path_factory) -> Path:
    """A copy of the workflow with no results."""
    return _copy_workflow(tmp_path_factory.mktemp("pipeline") / "wf")


# --- dry runs, lint, format -------------------------------------------------------------

@pytest.mark.parametrize("budget", BUDGETS)
def test_dry_run_resolves_the_whole_dag(workdir, budget):
    jobs = planned(snakemake(workdir, "-n", "figures", "--config", f"budget={budget}"))
    assert jobs["render"] >= 20 and jobs["groundtruth"] == 8 and jobs["material_ids"] == 4
    for rule in ("measure", "validate", "table01", "plot_scenes", "plot_colormap", "plot_curves",
                 "plot_comparison", "plot_convergence", "plot_maps", "plot_decomposition", "figures"):
        assert jobs.get(rule), rule
    assert not (workdir / "results").exists()


def test_tables_target_draws_nothing(workdir):
    jobs = planned(snakemake(workdir, "-n", "tables", "--config", "budget=smoke"))
    measured = sum(1 for f in catalogue.figures({**CONFIG, "budget": "smoke"}).values() if f.renders)
    assert jobs["measure"] == measured == 13 and jobs["validate"] == 1 and jobs["table01"] == 1
    assert not any(rule.startswith("plot_") for rule in jobs)


def test_a_subset_of_scenes_plans_only_their_figures(workdir, tmp_path):
    path = tmp_path / "subset.yaml"
    path.write_text(yaml.safe_dump({"budget": "smoke", "scenes": ["statue"],
                                    "convergence_scene": "statue"}))
    proc = snakemake(workdir, "-n", "figures", "--configfile", str(path))
    jobs = planned(proc)
    assert jobs["groundtruth"] == 2 and jobs["plot_curves"] == 1 and jobs["plot_comparison"] == 1
    assert "fig07_renders_statue" in proc.stdout and "cornell" not in proc.stdout


def test_paper_budget_has_the_supplementals_counts():
    prof = yaml.safe_load((ROOT / "config/config.yaml").read_text())["budgets"]["paper"]
    assert prof["spp"] == 32768
    assert prof["shown_learn_spp"] == {"default": 128, "bathroom": 512}
    assert prof["iterations"] == list(range(1, 17))
    assert prof["shown_iterations"] == [1, 8, 16] and len(prof["learn_spp"]) > 1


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


def test_slurm_profile_resolves_every_job(workdir):
    local = planned(snakemake(workdir, "-n", "figures", "--config", "budget=paper"))
    proc = snakemake(workdir, "-n", "-p", "figures", "--workflow-profile", "profiles/slurm",
                     "--config", "budget=paper", "--cores", "16")
    assert planned(proc) == local
    commands = re.findall(r"localbalance (?:render|groundtruth) .*", proc.stdout + proc.stderr)
    assert len(commands) == local["render"] + local["groundtruth"]
    assert all("--variant cuda_ad_rgb --threads 4 " in c for c in commands)
    profile = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    assert profile["executor"] == "slurm"
    for rule in ("render", "groundtruth"):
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
    "taken figure": ({"scene_settings": {"statue": {"curves": "fig02"}}}, ["statue", "fig02", "allowed"]),
}


@pytest.mark.parametrize("case", BAD)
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


# --- the smoke budget end to end -------------------------------------------------------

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


def test_every_table_has_its_rows(smoke):
    folder = smoke / "figures/smoke"
    assert len(_rows(folder / "table01_materials.csv")) == 13
    # smoke: M in {4, 8}, K in {1, 2}, shown M 8, shown K {1, 2}, alpha0 {0.1, 0.5, 0.9}, 1 seed
    expected = {"fig02_efficiency_cornell_box": 1 + 2 * 2 * 2, "fig06_renders_cornell_box": 1 + 2 * 2,
                "fig09_renders_bathroom": 5, "fig10_bathroom_three_strategies": 1 + 2,
                "fig11_convergence": 1 + 3 * 2, "fig12_efficiency_maps": 4 * 3,
                "fig13_efficiency_bathroom": 9, "fig14_variance_decomposition": 4 * 5,
                # per scene: a reference, each learner at M 8 and K {1, 2}, the ceiling, the
                # efficiency objective at K {1, 2}
                "fig15_learners": 4 * (1 + len(CONFIG["learner_comparison"]["learners"]) * 2 + 1 + 2)}
    for stem, n in expected.items():
        rows = _rows(folder / f"{stem}.csv")
        assert len(rows) == n, stem
        assert all(float(r["V"]) > 0 and float(r["V_image"]) > float(r["V"]) and float(r["T"]) > 0
                   and float(r["epsilon"]) > 0 and r["seeds"] == "1" for r in rows), stem
        md = (folder / f"{stem}.md").read_text()
        assert md.count("\n| ") == n + 1  # header and rows; the caption is not a table row
        assert (folder / f"{stem}.tex").read_text().count(r"\\") == n + 1
    refs = [r for r in _rows(folder / "fig10_bathroom_three_strategies.csv") if r["reference"] == "True"]
    assert [r["name"] for r in refs] == ["s3-none"] and float(refs[0]["epsilon_rel"]) == 1.0
    learners = _rows(folder / "fig15_learners.csv")
    assert {r["learner"] for r in learners if r["reference"] != "True"} == set(CONFIG["learner_comparison"]["learners"])
    assert all(float(r["epsilon_rel_weights"]) > 0 for r in learners)
    assert {float(r["epsilon_rel_weights"]) for r in learners if r["reference"] == "True"} == {1.0}


def test_every_render_agrees_with_the_ground_truth(smoke):
    rows = _rows(smoke / "figures/smoke/validation.csv")
    assert len(rows) == len({(r["scene"], r["name"], r["seed"]) for r in rows}) > 40
    bad = [(r["scene"], r["name"], r["z"]) for r in rows if r["valid"] != "True"]
    assert not bad
    assert all(abs(float(r["z"])) < 4 for r in rows)


def test_second_run_has_nothing_to_do(smoke, workdir):
    for target in (["figures"], []):  # `figures` is the default target
        proc = snakemake(smoke, "-n", *target, "--config", "budget=smoke")
        assert "Nothing to be done" in proc.stdout + proc.stderr
    fresh = planned(snakemake(workdir, "-n", "--config", "budget=smoke"))
    assert fresh == planned(snakemake(workdir, "-n", "figures", "--config", "budget=smoke"))


def test_single_figure_target_runs_only_its_own_jobs(smoke):
    for path in (smoke / "figures/smoke").glob("fig06_*"):
        path.unlink()
    jobs = planned(snakemake(smoke, "-n", "fig06", "--config", "budget=smoke"))
    assert jobs == {"measure": 1, "plot_comparison": 1, "fig06": 1}
    snakemake(smoke, "fig06", "--cores", "2", "--config", "budget=smoke")
    assert (smoke / "figures/smoke/fig06_renders_cornell_box.pdf").exists()
    snakemake(smoke, "claims", "--cores", "2", "--config", "budget=smoke")   # they read fig06's table


PLOTS = {f"plot_{f.kind}" for f in catalogue.figures({**CONFIG, "budget": "smoke"}).values()}
CLAIMS = {"claim_quantities", "claim_table"}   # the claims read the renders, ids and tables
RERUNS = {  # edited module -> exactly the rules of the jobs that rerun (with `figures`)
    "figures/draw": PLOTS,
    "figures/colormap": PLOTS,
    "measure/analysis": PLOTS | {"measure", "validate", "claim_table"},
    "pipeline/tables": PLOTS | {"measure", "validate", "table01"} | CLAIMS,
    "files/matid": PLOTS | {"material_ids"} | CLAIMS,   # figures/draw.py colours the material ids
    # the renders, and what reads them (the colour map reads none)
    "method/integrator": PLOTS - {"plot_colormap"} | {"render", "groundtruth", "measure", "validate"} | CLAIMS,
    # a package's __init__ runs before its modules
    "method/__init__": PLOTS - {"plot_colormap"} | {"render", "groundtruth", "measure", "validate"} | CLAIMS,
}


@pytest.mark.parametrize("module", RERUNS)
def test_editing_a_module_reruns_exactly_what_imports_it(smoke, tmp_path, module):
    """A copy of the finished smoke run (modification times kept); one module of its package
    gains a line; the dry run plans the jobs whose code imports it and nothing else, and
    an edit that restores the content plans nothing."""
    wd = tmp_path / "wf"
    shutil.copytree(smoke, wd, symlinks=True)
    source = wd / "src/localbalance" / f"{module}.py"
    original = source.read_text()
    source.write_text(original + "\n# an edit\n")
    jobs = planned(snakemake(wd, "-n", "figures", "--config", "budget=smoke"))
    assert set(jobs) == RERUNS[module] | {"figures"}, jobs
    if "render" in jobs:
        assert jobs["render"] == len(catalogue.series({**CONFIG, "budget": "smoke"})) and jobs["groundtruth"] == 8
    wd2 = tmp_path / "wf2"   # the same content in a newer file: the stamp keeps its time
    shutil.copytree(smoke, wd2, symlinks=True)
    (wd2 / "src/localbalance" / f"{module}.py").write_text(original)
    assert "Nothing to be done" in snakemake(wd2, "-n", "figures", "--config", "budget=smoke").stdout


def test_spp_change_reruns_the_renders(smoke, tmp_path):
    path = tmp_path / "spp.yaml"
    path.write_text(yaml.safe_dump({"budget": "smoke", "budgets": {"smoke": {"spp": 96}}}))
    jobs = planned(snakemake(smoke, "-n", "fig06", "--configfile", str(path)))
    assert jobs["render"] == 3 and "groundtruth" not in jobs  # 3 series; the ground truth keeps its spp


def test_failed_render_leaves_no_output(smoke):
    target = "results/smoke/renders/cornell-box/seed1/s2-global-M64"  # M*K = 128 > N: the CLI refuses
    proc = snakemake(smoke, target, "--cores", "2", "--config", "budget=smoke", check=False)
    assert proc.returncode != 0
    assert not (smoke / target).exists()
    assert "Nothing to be done" in snakemake(smoke, "-n", "figures", "--config",
                                             "budget=smoke").stdout


def test_report_has_every_figure_and_table(smoke):
    snakemake(smoke, "--report", "report.html", "--config", "budget=smoke")
    html = (smoke / "report.html").read_text()
    for stem in FIGURE_FILES:
        assert f"{stem}.png" in html, stem
    for name in ("fig11_convergence.gif", "table01_materials.csv", "validation.csv",
                 "fig06_renders_cornell_box.csv"):
        assert name in html, name
