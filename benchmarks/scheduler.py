"""Snakemake's own CPU time with and without the project's timer workaround
(localbalance.pipeline.scheduler), side by side on one toy workflow.

The toy keeps jobs ready while one runs, as the default run does (its renders take every
core): ``--steps`` jobs of ``--sleep`` seconds on one core, then a probe job that reads
the thread count and CPU seconds of Snakemake's main process (its shell's parent) while
more jobs wait. The jobs themselves take no CPU, so the main process's CPU is the
scheduler's. Runs alternate, workaround off and on, ``--repeats`` times.

    .venv/bin/python benchmarks/scheduler.py                 # 120 jobs of 0.5 s, 2 repeats
    .venv/bin/python benchmarks/scheduler.py --steps 40 --sleep 0.1 --repeats 1 --json out.json
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WAITING = 5   # jobs still ready when the probe runs

TOY = """
if config["workaround"]:
    include: {include!r}

rule all:
    input: expand("steps/{{i}}.txt", i=range({steps})), expand("tail/{{i}}.txt", i=range({waiting})), "probe.txt"

rule step:
    output: "steps/{{i}}.txt"
    priority: 2
    shell: "sleep {sleep}; touch {{output}}"

rule probe:
    output: "probe.txt"
    priority: 1
    shell: "sleep 1.5; (grep Threads /proc/$PPID/status; cut -d' ' -f14,15 /proc/$PPID/stat) > {{output}}"

rule tail:
    output: "tail/{{i}}.txt"
    shell: "touch {{output}}"
"""


def run(workdir: Path, steps: int, sleep: float, workaround: bool) -> dict:
    """One Snakemake run of the toy in ``workdir``: the main process's threads and CPU
    seconds when the probe ran (after ``steps`` jobs), and the run's wall time."""
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "Snakefile").write_text(TOY.format(include=str(ROOT / "workflow/rules/scheduler.smk"), steps=steps,
                                                  waiting=WAITING, sleep=sleep))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "--quiet",
                           "--config", f"workaround={workaround}"],
                          cwd=workdir, env=env, capture_output=True, text=True, timeout=3600)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"snakemake failed in {workdir}:\n{proc.stdout}\n{proc.stderr}")
    threads, ticks = (workdir / "probe.txt").read_text().splitlines()
    cpu = sum(map(int, ticks.split())) / os.sysconf("SC_CLK_TCK")
    return {"workaround": workaround, "threads": int(threads.split()[1]), "cpu_s": cpu, "wall_s": wall}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--steps", type=int, default=120, help="jobs before the probe")
    p.add_argument("--sleep", type=float, default=0.5, help="seconds of each job")
    p.add_argument("--repeats", type=int, default=2, help="runs of each, alternating")
    p.add_argument("--json", help="also write the runs to this JSON file")
    args = p.parse_args()
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            for workaround in (False, True):
                runs.append(run(Path(tmp) / f"{r}-{workaround}", args.steps, args.sleep, workaround))
                x = runs[-1]
                print(f"workaround {'on ' if workaround else 'off'}: {x['threads']:4d} threads, "
                      f"{x['cpu_s']:6.2f} s CPU of Snakemake's process after {args.steps} jobs "
                      f"of {args.sleep} s, run {x['wall_s']:.1f} s", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps({"steps": args.steps, "sleep_s": args.sleep, "runs": runs}, indent=1))


if __name__ == "__main__":
    main()
