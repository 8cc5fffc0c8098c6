"""Snakemake's re-evaluation timers (localbalance.pipeline.scheduler), counted in real
Snakemake runs of benchmarks/scheduler.py's toy workflow.

40 short jobs on one core, then a probe reads the thread count of Snakemake's main
process while more jobs wait. Without the workaround every finished job has started one
more timer chain, so the count exceeds the finished jobs; with the project's
scheduler.smk included, the main loop's few threads and one timer remain. Only the
thread counts are asserted; the CPU time is the benchmark's to measure.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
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
