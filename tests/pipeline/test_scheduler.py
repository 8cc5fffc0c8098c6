"""Snakemake's re-evaluation timers (localbalance.pipeline.scheduler), counted in real
Snakemake runs of benchmarks/scheduler.py's toy workflow.

40 short jobs on one core, then a probe reads the thread count of Snakemake's main
process while more jobs wait. Without the workaround every finished job has started one
more timer chain, so the count exceeds the finished jobs; with the project's
scheduler.smk included, the main loop's few threads and one timer remain. Only the
thread counts are asserted; the CPU time is the benchmark's to measure.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
STEPS = 40


@pytest.fixture(scope="module")
def toy_runs(tmp_path_factory) -> dict[bool, dict]:
    out = tmp_path_factory.mktemp("scheduler") / "runs.json"
    subprocess.run([sys.executable, str(ROOT / "benchmarks/scheduler.py"), "--steps", str(STEPS), "--sleep", "0.1",
                    "--repeats", "1", "--json", str(out)], check=True, capture_output=True, timeout=300)
    return {r["workaround"]: r for r in json.loads(out.read_text())["runs"]}


pytestmark = pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")


def test_snakemake_alone_starts_a_timer_chain_per_finished_job(toy_runs):
    """The upstream behaviour the workaround is for; where this fails, a Snakemake release
    has fixed it and the workaround can go."""
    assert toy_runs[False]["threads"] > STEPS / 2


def test_the_workaround_keeps_one_timer(toy_runs):
    assert toy_runs[True]["threads"] <= 6


def test_the_pipeline_includes_the_workaround():
    assert 'include: "workflow/rules/scheduler.smk"' in (ROOT / "Snakefile").read_text()


# ------------------------------------------------------------------ benchmark sampling
# A job that sleeps past Snakemake's 15 s of fast sampling and then spends its CPU: its
# benchmark counts that CPU only where a sample is taken after it began.
LATE_CPU = """
{include}

rule late_cpu:
    output: "own_cpu.txt"
    benchmark: "late_cpu.tsv"
    shell: "sleep {sleep}; {python} -c 'import time; t = time.process_time(); " \\
           "exec(\\"while time.process_time() - t < {spin}: pass\\"); print(time.process_time())' > {{output}}"
"""


def test_a_jobs_benchmark_counts_its_late_cpu_time_with_the_workaround(tmp_path):
    """The job's own CPU time (2 s, after 16 s asleep) against its benchmark file's: with
    scheduler.smk, at most the last second of sampling is lost; without, everything after
    Snakemake's fast sampling stopped (the upstream behaviour: where that case fails, a
    release has fixed it and the workaround can go). The two runs go at once: they sleep."""
    runs = {}
    for workaround in (True, False):
        folder = tmp_path / str(workaround)
        folder.mkdir()
        include = f"include: {str(ROOT / 'workflow/rules/scheduler.smk')!r}" if workaround else ""
        (folder / "Snakefile").write_text(LATE_CPU.format(include=include, sleep=16, spin=2.0, python=sys.executable))
        runs[workaround] = subprocess.Popen([sys.executable, "-m", "snakemake", "--cores", "1", "--quiet"],
                                            cwd=folder, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    counted, own = {}, {}
    for workaround, proc in runs.items():
        assert proc.wait(timeout=120) == 0
        folder = tmp_path / str(workaround)
        own[workaround] = float((folder / "own_cpu.txt").read_text())
        with open(folder / "late_cpu.tsv") as f:
            counted[workaround] = float(next(csv.DictReader(f, delimiter="\t"))["cpu_time"])
    assert counted[True] >= own[True] - 1.0, (counted, own)
    assert counted[False] < own[False] / 2, (counted, own)
