"""`localbalance time` run twice on the same folders, across seeds, and what its rounds cost.

Renders one scene's timed configurations at the default budget's sizes with `localbalance
render` (real jobs; --folders reuses those of an earlier run), then runs `localbalance time`
on all of them twice, as the pipeline's timing stage would, and reports:

- repeatability: per folder the second run's ratio over the first's (issue 13: within 5 %);
- seed dependence: the ratios of one configuration at every seed, all against the
  reference of the first seed, and their spread in units of their standard errors
  (χ² over the seeds; if it is about 1 the ratio does not depend on the seed);
- cost: the stage's seconds per round, each run's wall seconds per round and the render
  samples timed (the cost model from which the pipeline chooses R).

The configurations: per seed the reference and newton with global learning at M = 128,
K = 1, 2, 4, 8, 16, and grid-reuse-pooled with the efficiency objective at M = 128,
K = 1, 8, 16; at the first seed also newton direct at M = 128 and global and direct at
M = 32, and grid-reuse-pooled with the variance objective at M = 128 and both objectives
at M = 32.

    python benchmarks/timing_repeat.py [--scene scenes/cornell-indirect/scene.xml] [--rounds 5]
        [--render-spp 512] [--seeds 1 2 3] [--resolution 32 [--stride S]] [--folders DIR]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
NEWTON_KS, LEARNER_KS = "1,2,4,8,16", "1,8,16"


def series(seeds) -> dict[str, list[str]]:
    """Series name -> its `localbalance render` options (--out aside)."""
    out = {}
    for i, seed in enumerate(seeds):
        s = f"--seed {seed}".split()
        out[f"s2-none-seed{seed}"] = s
        runs = [("global", 128, "newton", "variance"), ("global", 128, "grid-reuse-pooled", "efficiency")]
        if i == 0:
            runs += [("direct", 128, "newton", "variance"), ("global", 32, "newton", "variance"),
                     ("direct", 32, "newton", "variance"), ("global", 128, "grid-reuse-pooled", "variance"),
                     ("global", 32, "grid-reuse-pooled", "variance"), ("global", 32, "grid-reuse-pooled", "efficiency")]
        for learning, M, learner, objective in runs:
            ks = NEWTON_KS if learner == "newton" else LEARNER_KS
            out[f"s2-{learning}-M{M}-{learner}-{objective}-seed{seed}"] = s + [
                "--learning", learning, "--learn-spp", str(M), "--iterations", ks, "--learner", learner,
                "--objective", objective]
    return out


def folders_of(root: str, name: str, options: list[str]) -> list[str]:
    if "--iterations" not in options:
        return [os.path.join(root, name)]
    ks = options[options.index("--iterations") + 1].split(",")
    return [os.path.join(root, name, f"K{k}") for k in ks]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default=os.path.join(HERE, "..", "scenes", "cornell-indirect", "scene.xml"))
    p.add_argument("--resolution", type=int, default=32)
    p.add_argument("--stride", type=int)
    p.add_argument("--spp", type=int, default=8192)
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--render-spp", type=int)
    p.add_argument("--threads", type=int)
    p.add_argument("--folders", help="render folders of an earlier run (rendered there if missing)")
    p.add_argument("--json", help="also write the report here")
    args = p.parse_args()
    cli = os.path.join(os.path.dirname(sys.executable), "localbalance")
    root = args.folders or tempfile.mkdtemp(prefix="timing_repeat-")
    size = ["--resolution", str(args.resolution)] + (["--stride", str(args.stride)] if args.stride else [])
    threads = ["--threads", str(args.threads)] if args.threads else []

    plan = series(args.seeds)
    t0 = time.perf_counter()
    for name, options in plan.items():
        out = os.path.join(root, name, "K{K}") if "--iterations" in options else os.path.join(root, name)
        if all(os.path.exists(os.path.join(f, "stats.json")) for f in folders_of(root, name, options)):
            continue
        subprocess.run([cli, "render", args.scene, "--spp", str(args.spp), *size, *threads, *options,
                        "--out", out], check=True, stderr=subprocess.DEVNULL)
    render_seconds = time.perf_counter() - t0
    reference = folders_of(root, f"s2-none-seed{args.seeds[0]}", [])[0]
    folders = [f for name, options in plan.items() for f in folders_of(root, name, options)]

    reports = []
    for run in range(2):
        out = os.path.join(root, f"time{run}.json")
        extra = (["--render-spp", str(args.render_spp)] if args.render_spp else []) + threads
        t1 = time.perf_counter()
        subprocess.run([cli, "time", reference, *folders, "--rounds", str(args.rounds), "--out", out, *extra],
                       check=True)
        with open(out, encoding="utf-8") as f:
            reports.append(dict(json.load(f), process_seconds=time.perf_counter() - t1))
    a, b = (r["folders"] for r in reports)
    name_of = {f: os.path.relpath(f, root) for f in folders}

    repeat = {name_of[f]: b[f]["time_ratio"] / a[f]["time_ratio"] for f in folders}
    seeds = {}
    for name, options in plan.items():
        if not name.endswith(f"seed{args.seeds[0]}"):
            continue
        stem = name.removesuffix(f"seed{args.seeds[0]}")
        for i, first in enumerate(folders_of(root, name, options)):
            per_seed = [folders_of(root, f"{stem}seed{s}", options)[i] for s in args.seeds]
            if not all(f in a for f in per_seed):
                continue
            for label, report in (("first", a), ("second", b)):
                ratios = [report[f]["time_ratio"] for f in per_seed]
                ses = [report[f]["time_ratio_se"] for f in per_seed]
                mean = statistics.fmean(ratios)
                chi2 = (sum(((r - mean) / se) ** 2 for r, se in zip(ratios, ses)) / (len(ratios) - 1)
                        if min(ses) > 0 else None)
                seeds.setdefault(name_of[first].replace(f"seed{args.seeds[0]}", "seed*"), {})[label] = {
                    "ratios": ratios, "se": ses, "spread": max(ratios) / min(ratios) - 1, "chi2_per_dof": chi2}
    cost = {"stage_seconds": [r["stage_seconds"] for r in reports],
            "process_seconds": [r["process_seconds"] for r in reports],
            "per_round_seconds": [r["stage_seconds"] / (args.rounds + 1) for r in reports],
            "wall_seconds_per_round": {}}
    for name, options in plan.items():
        first = folders_of(root, name, options)[0]
        cost["wall_seconds_per_round"][name] = {"wall": [r["folders"][first]["wall_seconds"] for r in reports],
                                                "render_spp_timed": a[first]["render_spp_timed"]}
    report = {"scene": os.path.relpath(args.scene, os.path.join(HERE, "..")), "resolution": args.resolution,
              "stride": args.stride, "spp": args.spp, "rounds": args.rounds, "render_spp": reports[0]["render_spp"],
              "seeds": args.seeds, "threads": reports[0]["threads"], "machine": reports[0]["processor"],
              "cores": reports[0]["cores"], "render_seconds": render_seconds,
              "load_average": [r["load_average_before"] + r["load_average_after"] for r in reports],
              "second_over_first": repeat, "max_deviation": max(abs(v - 1) for v in repeat.values()),
              "time_ratio_se_max": max(max(r["folders"][f]["time_ratio_se"] / r["folders"][f]["time_ratio"]
                                           for f in folders) for r in reports),
              "seed_dependence": seeds, "cost": cost, "folders": root,
              "runs": [{f: {k: r["folders"][f][k] for k in ("time_ratio", "time_ratio_se", "seconds")}
                        for f in folders} for r in reports]}
    print(f"{report['scene']}: second / first run of `localbalance time`, max |dev| "
          f"{report['max_deviation']:.4f}; largest relative SE {report['time_ratio_se_max']:.4f}; "
          f"{cost['per_round_seconds']} s per round", file=sys.stderr)
    for name in sorted(repeat):
        print(f"  {name:<58} {a[os.path.join(root, name)]['time_ratio']:.4f} "
              f"± {a[os.path.join(root, name)]['time_ratio_se']:.4f}   {repeat[name]:.4f}", file=sys.stderr)
    for name, value in seeds.items():
        print(f"  seeds {name}: " + "; ".join(
            f"{label} " + ", ".join(f"{r:.4f}±{s:.4f}" for r, s in zip(v["ratios"], v["se"]))
            + (f" (χ²/dof {v['chi2_per_dof']:.2f})" if v["chi2_per_dof"] is not None else "")
            for label, v in value.items()), file=sys.stderr)
    text = json.dumps(report, indent=2)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
