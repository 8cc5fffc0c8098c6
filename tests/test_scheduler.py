"""Snakemake's re-evaluation timers (localbalance.pipeline.scheduler), counted in a real
Snakemake run.

A toy workflow keeps jobs ready while one runs (one core): 40 short jobs, then a probe
that reads the thread count of Snakemake's main process (its shell's parent), while 5
more jobs wait. Without the workaround, every finished job has started one more timer
chain, so the count exceeds the finished jobs; with the project's scheduler.smk
included, only the main loop's few threads and one timer remain.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
STEPS = 40
TOY = f"""
if config["workaround"]:
    include: {str(ROOT / "workflow/rules/scheduler.smk")!r}

rule all:
    input: expand("steps/{{i}}.txt", i=range({STEPS})), expand("tail/{{i}}.txt", i=range(5)), "threads.txt"

rule step:
    output: "steps/{{i}}.txt"
    priority: 2
    shell: "sleep 0.1; touch {{output}}"

rule probe:
    output: "threads.txt"
    priority: 1
    shell: "sleep 1.5; grep Threads /proc/$PPID/status > {{output}}"

rule tail:
    output: "tail/{{i}}.txt"
    shell: "touch {{output}}"
"""


def main_process_threads(tmp_path: Path, workaround: bool) -> int:
    """The threads of Snakemake's main process after STEPS finished jobs, jobs still ready."""
    (tmp_path / "Snakefile").write_text(TOY)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "--quiet",
                           "--config", f"workaround={workaround}"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return int(re.fullmatch(r"Threads:\s*(\d+)\s*", (tmp_path / "threads.txt").read_text())[1])


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
def test_snakemake_alone_starts_a_timer_chain_per_finished_job(tmp_path):
    """The upstream behaviour the workaround is for; where this fails, a Snakemake release
    has fixed it and the workaround can go."""
    assert main_process_threads(tmp_path, workaround=False) > STEPS / 2


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
def test_the_workaround_keeps_one_timer(tmp_path):
    assert main_process_threads(tmp_path, workaround=True) <= 6


def test_the_pipeline_includes_the_workaround():
    assert 'include: "workflow/rules/scheduler.smk"' in (ROOT / "Snakefile").read_text()
