"""The fixed cost of a pipeline job, part by part (issue 15, "The rest of a job").

Question: what does a pipeline job cost besides its samples (the interpreter, the imports,
the scene's load, the kernels' compilation with a warm and a cold Dr.Jit kernel cache,
the folder written), for a render job and for a plot job, and does a plot job stay clear
of Dr.Jit?

Answer: no recorded answer. No commit message or committed doc quotes a run of this
script (drafted in ece9968, "timing (not yet run)"; f5def3e and eac5a23 changed it
without a result).

    .venv/bin/python benchmarks/studies/job_cost.py [--repeats 5] [--scene scenes/cornell-box/scene.xml]

A render job: the interpreter's start, ``import localbalance``, Mitsuba's import and
variant, the scene's load, the kernels' compilation (with Dr.Jit's on-disk kernel cache,
``$HOME/.drjit``, warm and cold), a 16², 4 spp render and its folder written; and
``localbalance render`` at 16², 4 spp end to end. A plot job: the interpreter, Snakemake's
script preamble (``snakemake.script``), matplotlib (the figures package) and colour-science,
and whether Dr.Jit stays out. Each part is timed inside a fresh interpreter; the whole
process's wall time from outside. The kinds of job are interleaved over the repeats
(medians and spreads; this machine may be shared). A cold cache is an empty ``HOME``;
the warm one is another private ``HOME``, filled by a first job (the user's own
``~/.drjit`` is neither read nor written).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))   # the repository (this file: benchmarks/studies/)
SCENE = os.path.join(ROOT, "scenes", "cornell-box", "scene.xml")


def render_job(scene: str, out: str) -> dict:
    """In a fresh interpreter: each part of a render job, seconds."""
    parts, t = {}, time.perf_counter()

    def lap(name):
        nonlocal t
        now = time.perf_counter()
        parts[name] = now - t
        t = now

    from localbalance import backend
    lap("import localbalance")
    backend.set_variant(backend.VARIANTS[0])   # as a render job does (variant auto)
    lap("import mitsuba, set the variant")
    from localbalance.files import outputs
    from localbalance.files.scenes import load_scene
    from localbalance.method.run import Configuration, run_series
    lap("import the method")
    scene = load_scene(scene, (16, 16))
    lap("load the scene")
    result = run_series(scene, Configuration(spp=4), [0], progress=False)[0]
    lap("render (compile + 16², 4 spp)")
    parts["of which compile (the warm-up pass)"] = result.stats["time_compile_s"]
    outputs.write([result], [out])
    lap("write the folder")
    return parts


def plot_job() -> dict:
    """In a fresh interpreter: each part of a plot job, seconds."""
    parts, t = {}, time.perf_counter()

    def lap(name):
        nonlocal t
        now = time.perf_counter()
        parts[name] = now - t
        t = now

    import snakemake.script  # noqa: F401  (what Snakemake's script preamble imports)
    lap("import snakemake.script")
    import localbalance.figures.common  # noqa: F401  (matplotlib: what a plot job draws with)
    lap("import localbalance.figures.common (matplotlib)")
    import colour  # noqa: F401
    lap("import colour")
    parts["drjit loaded"] = "drjit" in sys.modules
    return parts


def child(kind: str, scene: str, out: str) -> None:
    parts = render_job(scene, out) if kind == "render" else plot_job()
    print(json.dumps(parts))
    sys.stdout.flush()


def timed(cmd, env) -> tuple[float, str]:
    """Wall seconds of a process, and its stdout."""
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{proc.stderr}")
    return wall, proc.stdout


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--scene", default=SCENE)
    p.add_argument("--child", choices=("render", "plot"), help=argparse.SUPPRESS)
    p.add_argument("--out", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child:
        return child(args.child, args.scene, args.out)

    me, py = os.path.abspath(__file__), sys.executable
    cli = os.path.join(os.path.dirname(py), "localbalance")
    work = tempfile.mkdtemp(prefix="job_cost-")
    warm_home = os.path.join(work, "warm-home")
    os.makedirs(warm_home)
    env = dict(os.environ, HOME=warm_home, PYTHONDONTWRITEBYTECODE="1")
    timed([py, me, "--child", "render", "--scene", args.scene, "--out", os.path.join(work, "fill")], env)

    def cold_env():
        home = tempfile.mkdtemp(prefix="cold-home-", dir=work)
        return dict(env, HOME=home)

    jobs = {
        "python -c pass": lambda i: ([py, "-c", "pass"], env),
        "render job, warm kernel cache": lambda i: (
            [py, me, "--child", "render", "--scene", args.scene, "--out", os.path.join(work, f"w{i}")], env),
        "render job, cold kernel cache": lambda i: (
            [py, me, "--child", "render", "--scene", args.scene, "--out", os.path.join(work, f"c{i}")], cold_env()),
        "localbalance render 16², 4 spp, warm cache": lambda i: (
            [cli, "render", args.scene, "--resolution", "16", "--spp", "4", "--out", os.path.join(work, f"r{i}")],
            env),
        "localbalance render 16², 4 spp, cold cache": lambda i: (
            [cli, "render", args.scene, "--resolution", "16", "--spp", "4", "--out", os.path.join(work, f"k{i}")],
            cold_env()),
        "plot job": lambda i: ([py, me, "--child", "plot"], env),
    }
    walls = {name: [] for name in jobs}
    parts = {name: {} for name in jobs}
    load = os.getloadavg()
    try:
        for i in range(args.repeats):
            for name, make in (jobs.items() if i % 2 == 0 else reversed(jobs.items())):
                wall, out = timed(*make(i))
                walls[name].append(wall)
                if out.strip():
                    for part, value in json.loads(out).items():
                        parts[name].setdefault(part, []).append(value)
    finally:
        shutil.rmtree(work, ignore_errors=True)

    def summary(values):
        if isinstance(values[0], bool):
            return any(values)
        return {"median": statistics.median(values), "min": min(values), "max": max(values)}

    report = {"repeats": args.repeats, "scene": os.path.relpath(args.scene, ROOT),
              "cores": os.cpu_count(), "load_average_before": list(load), "load_average_after": list(os.getloadavg()),
              "jobs": {name: {"wall": summary(walls[name]), **{k: summary(v) for k, v in parts[name].items()}}
                       for name in jobs}}
    start = statistics.median(walls["python -c pass"])
    for name, entry in report["jobs"].items():   # the interpreter's start and exit, the script's own imports
        timed_parts = [v["median"] for k, v in entry.items() if k != "wall" and isinstance(v, dict)
                       and not k.startswith("of which")]
        if timed_parts:
            entry["the rest: start, exit"] = {"median": entry["wall"]["median"] - sum(timed_parts),
                                              "of which python -c pass": start}
    for name, entry in report["jobs"].items():
        print(f"{name}: {entry['wall']['median']:.3f} s wall (min {entry['wall']['min']:.3f}, "
              f"max {entry['wall']['max']:.3f})", file=sys.stderr)
        for part, value in entry.items():
            if part != "wall":
                print(f"    {part}: " + (f"{value['median']:.3f} s" if isinstance(value, dict) else str(value)),
                      file=sys.stderr)
    json.dump(report, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
