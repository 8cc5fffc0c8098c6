"""The cluster path through a real SLURM: the smoke budget through sbatch with
profiles/slurm-local, its per-sample values equal to a local run's bit for bit, and a job
cancelled mid-run and a job over its time limit, each retried (the profile's `retries`) to
the end, with nothing half-written taken as done.

Not part of `make test` (its name is not test_*.py): `make slurm` runs it inside the one-node
SLURM of tools/slurm-local.sh (SLURM_CONF set), and CI runs that after the suite. Every run
is in its own copy of the workflow (tests/workflow/test_pipeline.py's), so the checkout's results/
stay untouched; the local run is conftest.py's `smoke`.
"""

from __future__ import annotations

import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from localbalance.files.exr import read_exr
from localbalance.files.outputs import RenderFolder
from localbalance.vocabulary import Row

from snakemake_run import ROOT, copy_workflow
from test_pipeline import RENDERS, SMOKE as SMOKE_PLAN, expected_jobs

PROFILE = ("--workflow-profile", "profiles/slurm-local")
SMOKE = ("--config", "budget=smoke")
# the tables' columns that come from a clock (the timing stage's ratios, each job's own)
CLOCKED = {Row.EPSILON_REL, Row.EPSILON_REL_IMAGE, Row.EPSILON_REL_JOB_CLOCK, Row.TIME_RATIO, Row.T_JOB_CLOCK}
CLOCKED |= {c + suffix for c in CLOCKED for suffix in (Row.SE, Row.DF)}   # a clock's df: its rounds
# the tables of per-sample values: Table 1, the validation, each figure's table
TABLES = ("table01_materials.csv", "validation.csv", "fig*.csv")
# the jobs that sbatch runs: every render, batch, ground truth and timing, and the id maps
CLUSTER_RULES = RENDERS | {"material_ids"}
# a job of the smoke budget that runs the CLI for some seconds
CANCELLED = "results/smoke/renders/bathroom/seed1/learners"
CANCELLED_LOG = "logs/smoke/renders/bathroom/seed1/learners.log"
# a ground truth whose first attempt cannot finish within its 1-minute limit on any host: the
# CLI process of that attempt (alone) sleeps OVERTIME_BLOCK_S before it starts, by a
# sitecustomize.py on the run's PYTHONPATH (overtime_hook); the retry's limit is 10 minutes
SLOW = "results/smoke/groundtruth/cornell-box/direct"
SLOW_LIMIT = "groundtruth:runtime=1 if attempt == 1 else 10"
# 5 minutes: far past the limit and SLURM's look at it (every 30 s) and its KillWait (5 s),
# but short of the finish()'s timeout, should SLURM not end the job at all
OVERTIME_BLOCK_S = 300
# what SLURM may take to end a job of a 1-minute limit: the limit, a 30-s period of its
# checks, KillWait, and a minute of slack (the first runs took 75 s)
OVERTIME_ENDED_S = 150
OVERTIME_HOOK = """\
# the first `python -m localbalance groundtruth` inside a SLURM job sleeps; written by
# tests/workflow/cluster_slurm.py (test_a_job_over_its_time_limit_is_retried)
import os, sys, time

if "SLURM_JOB_ID" in os.environ and sys.orig_argv[1:4] == ["-m", "localbalance", "groundtruth"]:
    try:
        fd = os.open({marker!r}, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        pass   # a later attempt: it renders
    else:
        os.write(fd, os.environ["SLURM_JOB_ID"].encode())
        os.close(fd)
        time.sleep({seconds})
"""

pytestmark = pytest.mark.skipif("SLURM_CONF" not in os.environ,
                                reason="needs a SLURM: `make slurm` starts one (tools/slurm-local.sh)")


def start(workdir: Path, *args: str, pythonpath: tuple[Path, ...] = ()) -> tuple[subprocess.Popen, Path]:
    """`snakemake ARGS` in ``workdir`` in the background, as tests/workflow/test_pipeline.py's
    snakemake() runs it (the package of workdir/src, then the folders of ``pythonpath``); its
    output goes to workdir/run-N.log."""
    log = workdir / f"run-{len(list(workdir.glob('run-*.log')))}.log"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(workdir / "src"), *map(str, pythonpath), env.get("PYTHONPATH", "")])
    env["PATH"] = os.pathsep.join(p for p in env["PATH"].split(os.pathsep) if p != os.path.dirname(sys.executable))
    with open(log, "w") as f:
        proc = subprocess.Popen([sys.executable, "-m", "snakemake", *args], cwd=workdir, env=env,
                                stdout=f, stderr=subprocess.STDOUT)
    return proc, log


def finish(proc: subprocess.Popen, log: Path, timeout: float = 1800) -> str:
    """The output of a snakemake of start(), once it ended; AssertionError with it if it
    failed, or if it did not end within ``timeout`` seconds (then it is stopped)."""
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.terminate()   # Snakemake cancels its SLURM jobs
        proc.wait(timeout=120)
        raise AssertionError(f"{' '.join(map(str, proc.args))} did not end within {timeout} s:\n"
                             f"{log.read_text()[-8000:]}") from None
    text = log.read_text()
    assert proc.returncode == 0, f"{' '.join(map(str, proc.args))} failed:\n{text[-8000:]}"
    return text


def run(workdir: Path, *args: str, pythonpath: tuple[Path, ...] = ()) -> str:
    return finish(*start(workdir, *args, pythonpath=pythonpath))


def sacct(text: str) -> list[dict]:
    """The SLURM jobs of the Snakemake run whose output is ``text`` (its run ID is their
    name): id, state, time limit, partition, and the rule (the plugin's comment)."""
    run_id = re.search(r"SLURM run ID: (\S+)", text)[1]
    out = subprocess.run(["sacct", "-X", "-n", "-P", "--name", run_id,
                          "-o", "JobIDRaw,State,Timelimit,Partition,Comment%300"],
                         capture_output=True, text=True, check=True).stdout
    jobs = []
    for line in out.splitlines():
        jobid, state, limit, partition, comment = line.split("|")
        rule = re.fullmatch(r"rule_(.+?)(?:_wildcards_.*)?", comment)[1]
        jobs.append({"id": jobid, "state": state.split()[0], "limit": limit, "partition": partition, "rule": rule})
    return jobs


def table(path: Path) -> list[dict]:
    """A table's rows without the clocked columns."""
    with open(path, newline="") as f:
        return [{k: v for k, v in row.items() if k not in CLOCKED} for row in csv.DictReader(f)]


def arrays(folder: Path) -> dict[str, bytes]:
    """Every array of a results folder, by file and channel, as raw bytes: the EXR channels,
    the weights' histories and the material-id maps (the rest is clocks and paths)."""
    out = {}
    for path in sorted(folder.rglob("*")):
        key = str(path.relative_to(folder))
        if path.suffix == ".exr":
            out |= {f"{key}:{c}": np.ascontiguousarray(a).tobytes() for c, a in read_exr(path).items()}
        elif path.suffix == ".npz":
            with np.load(path) as z:
                out |= {f"{key}:{k}": z[k].tobytes() for k in z.files}
        elif path.suffix == ".npy":
            out[key] = np.load(path).tobytes()
    return out


def same_arrays(a: Path, b: Path) -> list[str]:
    """The arrays that differ between two results folders (or that one lacks)."""
    x, y = arrays(a), arrays(b)
    return sorted(k for k in x.keys() | y.keys() if x.get(k) != y.get(k))


@pytest.fixture(scope="session")
def cluster(tmp_path_factory) -> tuple[Path, str]:
    """A copy of the workflow in which `snakemake figures` (smoke) ran through the SLURM
    profile, and its output."""
    wd = copy_workflow(tmp_path_factory.mktemp("slurm") / "wf", copy_src=True)
    return wd, run(wd, "figures", *PROFILE, *SMOKE)


def test_every_render_job_goes_through_sbatch(cluster):
    """Every render, batch, ground-truth and timing job (and the id maps) ran as a SLURM
    job of the `cpu` partition that completed, as many as a local run has; the tables and
    plots ran on the submitting node.
    Caught: the profile without `executor: slurm` (every job local, none in sacct)."""
    wd, text = cluster
    jobs = sacct(text)
    counts = {}
    for job in jobs:
        counts[job["rule"]] = counts.get(job["rule"], 0) + 1
    assert counts == {r: n for r, n in expected_jobs(SMOKE_PLAN).items() if r in CLUSTER_RULES}
    assert {j["state"] for j in jobs} == {"COMPLETED"}
    assert {j["partition"] for j in jobs} == {"cpu"}


def test_every_render_is_validated(cluster):
    """The validation table has a row for every render and seed, and each agrees with its
    ground truth.
    Caught: a validation table cut to its first row."""
    wd, _ = cluster
    rows = table(wd / "figures/smoke/validation.csv")
    assert rows and all(r[Row.VALID] == "True" for r in rows)


def test_per_sample_values_equal_a_local_runs(cluster, smoke):
    """The tables' columns but the clocked ones, and every array of every render, ground
    truth and id map, are the local run's, bit for bit.
    Caught: profiles/slurm-local/cluster.yaml setting the ground truths' seed to 1002."""
    wd, _ = cluster
    names = sorted({p.name for pattern in TABLES for p in (smoke / "figures/smoke").glob(pattern)})
    assert len(names) > 3
    for name in names:
        assert table(wd / "figures/smoke" / name) == table(smoke / "figures/smoke" / name), name
    assert same_arrays(wd / "results/smoke", smoke / "results/smoke") == []


def test_a_job_cancelled_mid_run_is_retried(tmp_path, smoke):
    """`scancel` of a batch job while its CLI runs: the run names the job as CANCELLED,
    submits it again, and completes; the folder is the local run's, bit for bit, and the
    same command then has nothing to do.
    Caught: `retries: 0` in the profile (the run stops at the cancelled job); and, found,
    the plugin's default status command, sacct, with which the run waited for the
    cancelled job forever (its state "CANCELLED by 0")."""
    wd = copy_workflow(tmp_path / "wf", copy_src=True)
    args = (CANCELLED, *PROFILE, *SMOKE)
    proc, log = start(wd, *args)
    deadline = time.monotonic() + 600
    while not (wd / CANCELLED_LOG).exists():   # the job's shell command has started
        assert proc.poll() is None and time.monotonic() < deadline, log.read_text()
        time.sleep(0.1)
    running = subprocess.run(["squeue", "-h", "-t", "RUNNING", "-o", "%i %k"], capture_output=True,
                             text=True, check=True).stdout
    jobid = next(line.split()[0] for line in running.splitlines() if "rule_render_batch_" in line)
    subprocess.run(["scancel", jobid], check=True)
    text = finish(proc, log, timeout=600)
    assert f"SLURM-job '{jobid}' failed, SLURM status is: 'CANCELLED'" in text
    jobs = sacct(text)
    assert [j["state"] for j in jobs] == ["CANCELLED", "COMPLETED"]
    assert same_arrays(wd / CANCELLED, smoke / CANCELLED) == []
    assert "Nothing to be done" in run(wd, *args)


def overtime_hook(workdir: Path) -> Path:
    """A folder with a sitecustomize.py (OVERTIME_HOOK) that makes the first ground-truth CLI
    process of a SLURM job sleep OVERTIME_BLOCK_S, once (its marker: workdir/first-attempt)."""
    folder = workdir / "overtime-hook"
    folder.mkdir()
    marker = str(workdir / "first-attempt")
    (folder / "sitecustomize.py").write_text(OVERTIME_HOOK.format(marker=marker, seconds=OVERTIME_BLOCK_S))
    return folder


def test_a_job_over_its_time_limit_is_retried(tmp_path):
    """A ground truth that outlives its 1-minute limit: SLURM ends it (TIMEOUT, within
    OVERTIME_ENDED_S; its log says why), the run names the job and submits it again with
    the retry's limit, and the folder it leaves is whole, at the budget's count; the same
    command then has nothing to do.
    It outlives its limit by construction, not by the host's speed: the job goes through
    sbatch, the plugin's job step and the rule's shell command as any other, but the CLI
    process of its first attempt sleeps 5 minutes before it starts (a sitecustomize.py on the
    run's PYTHONPATH, overtime_hook: in a SLURM job, `-m localbalance groundtruth`, the first
    time only), a wall-clock wait that a host ten times faster waits as long; the retry
    renders the smoke budget's count, seconds on any host, within its 10 minutes. (Before, a
    count of 500 M samples was slow only at 3 M samples/s, and completed within the limit
    on a faster host.)
    Caught: `OverTimeLimit=5` in the slurm.conf of tools/slurm-local.sh (with the count of
    before: the first attempt ran 3.5 minutes past its 1-minute limit and completed). Not
    tried with the sleeping attempt: it would complete 5 minutes in, before SLURM's 6; a
    smaller OverTimeLimit would fail the bound on the time it ran."""
    wd = copy_workflow(tmp_path / "wf", copy_src=True)
    hook = (overtime_hook(wd),)
    args = (SLOW, *PROFILE, *SMOKE, "--set-resources", SLOW_LIMIT)
    text = run(wd, *args, pythonpath=hook)
    jobs = sacct(text)
    assert [(j["state"], j["limit"]) for j in jobs] == [("TIMEOUT", "00:01:00"), ("COMPLETED", "00:10:00")]
    assert (wd / "first-attempt").read_text() == jobs[0]["id"]   # the attempt that slept
    elapsed = subprocess.run(["sacct", "-X", "-n", "-P", "-j", jobs[0]["id"], "-o", "ElapsedRaw"],
                             capture_output=True, text=True, check=True).stdout.split()
    assert 60 <= int(elapsed[0]) <= OVERTIME_ENDED_S, elapsed
    assert f"SLURM-job '{jobs[0]['id']}' failed, SLURM status is: 'TIMEOUT'" in text
    slurm_log = re.search(rf"(\S+/slurm_logs/\S+/{jobs[0]['id']}\.log)", text)[1]
    assert "DUE TO TIME LIMIT" in Path(slurm_log).read_text()
    folder = RenderFolder(wd / SLOW)
    spp = yaml.safe_load((wd / "config/config.yaml").read_text())["budgets"]["smoke"]["groundtruth_spp"]
    assert folder.stats["spp"] == spp and folder.image.shape == (16, 16, 3)
    assert "Nothing to be done" in run(wd, *args, pythonpath=hook)


def test_the_script_refuses_without_root():
    """Run by `nobody`, tools/slurm-local.sh says in one line that it needs root, with exit
    status 2, and writes nothing. `nobody` runs a copy of the script in a folder of mode
    0777 (and from there), so that the test holds where the checkout lies in a folder
    `nobody` cannot read (root's home, mode 0700: there bash could not read the script,
    exit status 1, and the root check was never reached).
    Caught: the root check left out of `start` (the script refused for another reason,
    /etc/slurm/slurm.conf of the running SLURM)."""
    top = Path(tempfile.mkdtemp())
    try:
        top.chmod(0o777)
        script = top / "slurm-local.sh"
        shutil.copy(ROOT / "tools/slurm-local.sh", script)
        script.chmod(0o755)
        proc = subprocess.run(["runuser", "-u", "nobody", "--", str(script), "start", str(top / "slurm")],
                              cwd=top, capture_output=True, text=True, timeout=60)
        assert (proc.returncode, proc.stdout) == (2, ""), proc.stderr
        assert proc.stderr.count("\n") == 1 and "needs root" in proc.stderr, proc.stderr
        assert not any((top / "slurm").iterdir())
    finally:
        shutil.rmtree(top)


def test_the_script_refuses_a_second_slurm_while_one_runs():
    """While `make slurm`'s SLURM runs, a second `start` says in one line that one runs and
    how to stop it, with exit status 2; it writes nothing and leaves the running one's
    /etc/slurm/slurm.conf as it was. (A link to a SLURM that no longer runs, left by a killed
    run, is replaced instead: the script's `stale_link`.)
    Meant to catch `stale_link` taking every link of the script's as stale (a second start
    would relink /etc/slurm/slurm.conf under the running SLURM); that bug was not tried, as
    it needs a second SLURM started beside the one the test runs in."""
    system_conf = Path("/etc/slurm/slurm.conf")
    link = os.readlink(system_conf)
    top = Path(tempfile.mkdtemp())
    try:
        proc = subprocess.run([str(ROOT / "tools/slurm-local.sh"), "start", str(top / "slurm")],
                              capture_output=True, text=True, timeout=60)
        assert (proc.returncode, proc.stdout) == (2, "")
        assert proc.stderr.count("\n") == 1 and "that runs; stop it first" in proc.stderr, proc.stderr
        assert not any((top / "slurm").iterdir())
        assert os.readlink(system_conf) == link
    finally:
        shutil.rmtree(top)
