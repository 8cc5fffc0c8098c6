"""How render jobs should share the cores: one job at a time on every core, or
one job per core on one thread each (config ``render_threads``).

It runs one scene and seed's render jobs of a budget, the commands Snakemake runs
(``localbalance render`` with the catalogue's arguments), both ways, alternating which
goes first over the repeats: one after another with ``--threads CORES``, and CORES at a
time with ``--threads 1``. It prints each arrangement's wall time, the CPU seconds the
jobs used, and the ratio of the two walls; the first repeat warms Dr.Jit's kernel cache
and is not counted. One job per core overlaps a job's single-threaded parts (start,
scene load, the learners' steps) with another's kernels, but leaves a core idle when the
last job runs alone; the CPU seconds show which of the two costs more.

    python benchmarks/render_threads.py [--budget default] [--scene statue] [--seed 1]
        [--jobs 6] [--repeats 3] [--cores 2]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

import common


def commands(budget: str, scene: str, seed: int, count: int) -> list[tuple[str, list[str]]]:
    """(series, `localbalance render` arguments without --out and --threads) of at most
    ``count`` render jobs of (scene, seed) that render alone, spread over the plan's order."""
    from localbalance.pipeline.plan import build_plan

    config = yaml.safe_load(common.CONFIG.read_text(encoding="utf-8"))
    plan = build_plan({**config, "budget": budget})
    series = [s for sc, sd, s in plan.jobs if sc == scene and sd == seed]
    if not series:
        raise SystemExit(f"render_threads.py: --scene {scene} --seed {seed} has no render job in budget {budget}")
    return [(s, [sys.executable, "-m", "localbalance", "render", common.scene_path(scene), *plan.render_spec(s).argv(),
                 "--seed", str(seed), "--variant", "llvm_ad_rgb"])
            for s in series[:: max(1, len(series) // count)][:count]]


def run(jobs: list[tuple[str, list[str]]], threads: int, at_once: int, folder: str) -> tuple[float, float]:
    """(wall seconds, CPU seconds of the children) of every job, ``at_once`` at a time, each
    with ``--threads threads``, into a fresh ``folder``."""
    from localbalance.pipeline import names

    shutil.rmtree(folder, ignore_errors=True)
    before, t0 = os.times(), time.perf_counter()

    def one(job):
        series, cmd = job
        out = names.series_out(os.path.join(folder, series), series)
        subprocess.run(cmd + ["--out", out, "--threads", str(threads)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    with ThreadPoolExecutor(at_once) as pool:
        list(pool.map(one, jobs))
    wall, after = time.perf_counter() - t0, os.times()
    return wall, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--budget", default="default")
    p.add_argument("--scene", default="statue")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--jobs", type=int, default=6, help="render jobs per arrangement (default %(default)s)")
    p.add_argument("--repeats", type=int, default=3, help="counted repeats of both (default %(default)s)")
    p.add_argument("--cores", type=int, default=os.cpu_count(), help="(default: this machine's, %(default)s)")
    args = p.parse_args()

    work = tempfile.mkdtemp(prefix="render_threads-")
    try:
        jobs = commands(args.budget, args.scene, args.seed, args.jobs)
        arrangements = {f"one at a time, {args.cores} threads": (args.cores, 1),
                        f"{args.cores} at a time, 1 thread": (1, args.cores)}
        results = {name: [] for name in arrangements}
        load = os.getloadavg()
        for r in range(args.repeats + 1):
            order = list(arrangements.items()) if r % 2 else list(reversed(arrangements.items()))
            for name, (threads, at_once) in order:
                wall, cpu = run(jobs, threads, at_once, os.path.join(work, "out"))
                if r:   # repeat 0 fills the kernel cache
                    results[name].append((wall, cpu))
                print(f"repeat {r}{'' if r else ' (warm-up)'}: {name}: {wall:.1f} s wall, {cpu:.1f} CPU s",
                      file=sys.stderr)
    finally:
        shutil.rmtree(work, ignore_errors=True)

    print(f"{len(jobs)} render jobs of {args.scene}, seed {args.seed}, budget {args.budget}; {args.cores} cores; "
          f"{args.repeats} repeats; load average before {load[0]:.2f}, after {os.getloadavg()[0]:.2f}")
    for name, rows in results.items():
        print(f"  {name}: wall {common.median_spread(w for w, _ in rows)} s, "
              f"CPU {common.median_spread(c for _, c in rows)} s")
    (serial, parallel) = results.values()
    print("  wall ratio, one at a time / one per core: "
          + common.median_spread(s[0] / q[0] for s, q in zip(serial, parallel)))
    print(f"  (medians: {statistics.median(s[0] for s in serial) / statistics.median(q[0] for q in parallel):.3f})")


if __name__ == "__main__":
    main()
