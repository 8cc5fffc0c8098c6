"""`localbalance time` run twice on the same folders, across seeds, and what its rounds cost.

Question: does `localbalance time` give the same time ratios when run again on the same
folders (issue 13: within 5 %), does a configuration's time ratio depend on the seed (can
the timing stage time one seed for all), and what does a round cost?

Answer: no recorded answer. No commit message or committed doc quotes a run of this
script (drafted in ece9968, "timing (not yet run)"; f5def3e, e0ca5d3 and 5d5c80f changed
it without a result). The pipeline times each unit on the first seed (docs/pipeline.md,
"The timing stage"); the repeatability of its timing stage is what
benchmarks/timing_compare.py checks (issue 26).

    .venv/bin/python benchmarks/studies/timing_repeat.py [--scene scenes/cornell-indirect/scene.xml] [--rounds 5]
        [--render-spp 256] [--seeds 1 2 3] [--resolution 512 --stride 16] [--folders DIR]

It renders one scene's timed configurations with `localbalance render` (real jobs;
--folders reuses those of an earlier run), then runs `localbalance time` twice on each of
two timings of a scene, as the pipeline's timing stage had them when this was written
(f5def3e):

- the curves' (Figs. 2-4, 6-9, 13): the reference and newton with global and direct
  learning at M = 32 and 128, K = 1, 2, 4, 8, 16, N = 8192; with, for the seed question,
  the reference and global learning at M = 128 of every further seed;
- the learners' objective panel (Fig. 15): the reference at N = 4096 and grid-reuse-pooled
  under each objective at M = 128, K = 1, 8, 16.

It reports:

- repeatability: per folder the second run's ratio over the first's;
- seed dependence: the ratios of one configuration at every seed, all against the first
  seed's reference, their spread, and χ² per degree of freedom from their standard errors
  (about 1 where the ratio does not depend on the seed); and, machine-independent, the
  spread over the seeds of its rays per sample (stats.json);
- cost: each run's wall seconds per round and the stage's seconds per round (the model
  from which the pipeline chooses R), and the largest relative standard error.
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
ROOT = os.path.dirname(os.path.dirname(HERE))   # the repository (this file: benchmarks/studies/)
NEWTON_KS, LEARNER_KS = (1, 2, 4, 8, 16), (1, 8, 16)


def timings(seeds, spp: int) -> dict[str, dict[str, list[str]]]:
    """timing -> series name -> its `localbalance render` options (--out aside); the first
    series of a timing is its reference."""
    first, others = seeds[0], seeds[1:]

    def learned(learning, M, seed, ks=NEWTON_KS, learner="newton", objective="variance", N=spp):
        return [f"--spp={N}", f"--seed={seed}", f"--learning={learning}", f"--learn-spp={M}",
                f"--iterations={','.join(map(str, ks))}", f"--learner={learner}", f"--objective={objective}"]

    curves = {f"s2-none-seed{first}": [f"--spp={spp}", f"--seed={first}"]}
    for learning in ("global", "direct"):
        for M in (32, 128):
            curves[f"s2-{learning}-M{M}-seed{first}"] = learned(learning, M, first)
    for seed in others:
        curves[f"s2-none-seed{seed}"] = [f"--spp={spp}", f"--seed={seed}"]
        curves[f"s2-global-M128-seed{seed}"] = learned("global", 128, seed)
    N = spp // 2
    panel = {f"s2-none-N{N}-seed{first}": [f"--spp={N}", f"--seed={first}"]}
    for objective in ("variance", "efficiency"):
        panel[f"s2-global-M128-grid-reuse-pooled-{objective}-N{N}-seed{first}"] = learned(
            "global", 128, first, LEARNER_KS, "grid-reuse-pooled", objective, N)
    return {"curves": curves, "objective panel": panel}


def folders_of(root: str, name: str, options: list[str]) -> list[str]:
    """The render folders of one series: one per K, or the reference's."""
    ks = next((o.split("=")[1] for o in options if o.startswith("--iterations=")), None)
    return [os.path.join(root, name)] if ks is None else [os.path.join(root, name, f"K{k}") for k in ks.split(",")]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default=os.path.join(ROOT, "scenes", "cornell-indirect", "scene.xml"))
    p.add_argument("--resolution", type=int, default=32, help="the film's")
    p.add_argument("--stride", type=int, help="render the lattice of every S-th film pixel")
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
    size = [f"--resolution={args.resolution}"] + ([f"--stride={args.stride}"] if args.stride else [])
    threads = [f"--threads={args.threads}"] if args.threads else []
    plan = timings(args.seeds, args.spp)

    t0 = time.perf_counter()
    for series in plan.values():
        for name, options in series.items():
            if all(os.path.exists(os.path.join(f, "stats.json")) for f in folders_of(root, name, options)):
                continue
            out = os.path.join(root, name, "K{K}") if len(folders_of(root, name, options)) > 1 \
                else os.path.join(root, name)
            subprocess.run([cli, "render", args.scene, *size, *threads, *options, "--out", out], check=True,
                           stderr=subprocess.DEVNULL)
    render_seconds = time.perf_counter() - t0

    runs = {}   # timing -> [report of the first run, of the second]
    for timing, series in plan.items():
        folders = [f for name, options in series.items() for f in folders_of(root, name, options)]
        extra = ([f"--render-spp={args.render_spp}"] if args.render_spp else []) + threads
        for r in range(2):
            out = os.path.join(root, f"{timing.replace(' ', '-')}-{r}.json")
            t1 = time.perf_counter()
            subprocess.run([cli, "time", *folders, f"--rounds={args.rounds}", f"--out={out}", *extra], check=True)
            with open(out, encoding="utf-8") as f:
                runs.setdefault(timing, []).append(dict(json.load(f), process_seconds=time.perf_counter() - t1))

    name = {}
    repeat, se_max, cost, seeds = {}, 0.0, {}, {}
    for timing, (a, b) in runs.items():
        for f in a["folders"]:
            name[f] = os.path.relpath(f, root)
            repeat[name[f]] = b["folders"][f]["time_ratio"] / a["folders"][f]["time_ratio"]
            se_max = max(se_max, *(r["folders"][f]["time_ratio_se"] / r["folders"][f]["time_ratio"] for r in (a, b)))
        cost[timing] = {"stage_seconds": [r["stage_seconds"] for r in (a, b)],
                        "process_seconds": [r["process_seconds"] for r in (a, b)],
                        "per_round_seconds": [r["stage_seconds"] / (args.rounds + 1) for r in (a, b)],
                        "run_wall_seconds_per_round": {
                            series: [r["folders"][folders_of(root, series, options)[0]]["wall_seconds"] for r in (a, b)]
                            for series, options in plan[timing].items()},
                        "render_spp": a["render_spp"], "fixed_cost_per_pass_s": a["folders"][next(iter(a["folders"]))][
                            "fixed_cost_per_pass_s"]}
    curves = plan["curves"]
    groups = {"reference": [folders_of(root, f"s2-none-seed{s}", [])[0] for s in args.seeds]}
    for i, k in enumerate(NEWTON_KS):
        groups[f"global M=128 K={k}"] = [folders_of(root, f"s2-global-M128-seed{s}",
                                                    curves[f"s2-global-M128-seed{s}"])[i] for s in args.seeds]
    for kind, group in groups.items():
        for label, r in zip(("first", "second"), runs["curves"]):
            ratios = [r["folders"][f]["time_ratio"] for f in group]
            ses = [r["folders"][f]["time_ratio_se"] for f in group]
            mean = statistics.fmean(ratios)
            chi2 = (sum(((x - mean) / se) ** 2 for x, se in zip(ratios, ses)) / (len(ratios) - 1)
                    if len(ratios) > 1 and min(ses) > 0 else None)
            seeds.setdefault(kind, {})[label] = {"ratios": ratios, "se": ses,
                                                 "spread": max(ratios) / min(ratios) - 1, "chi2_per_dof": chi2}
        rays = []   # a machine-independent cost: how far it moves with the seed
        for f in group:
            with open(os.path.join(f, "stats.json"), encoding="utf-8") as stats:
                rays.append(json.load(stats)["rays_per_sample"])
        seeds[kind]["rays_per_sample"] = {"per_seed": rays, "spread": max(rays) / min(rays) - 1}
    first = runs["curves"][0]
    report = {"scene": os.path.relpath(args.scene, ROOT), "resolution": args.resolution,
              "stride": args.stride, "spp": args.spp, "rounds": args.rounds, "seeds": args.seeds,
              "threads": first["threads"], "machine": first["machine"],
              "load_average": {t: [r["load_average_before"] + r["load_average_after"] for r in v]
                               for t, v in runs.items()},
              "render_seconds": render_seconds, "second_over_first": repeat,
              "max_deviation": max(abs(v - 1) for v in repeat.values()), "relative_se_max": se_max,
              "seed_dependence": seeds, "cost": cost, "folders": root,
              "runs": {t: [{name[f]: {k: e[k] for k in ("time_ratio", "time_ratio_se", "seconds")}
                            for f, e in r["folders"].items()} for r in v] for t, v in runs.items()}}
    print(f"{report['scene']}: second / first `localbalance time`, max |dev| {report['max_deviation']:.4f}; "
          f"largest relative SE {se_max:.4f}", file=sys.stderr)
    for timing, (a, b) in runs.items():
        print(f"  {timing}: {cost[timing]['per_round_seconds']} s per round; load "
              f"{report['load_average'][timing]}", file=sys.stderr)
        for f, e in a["folders"].items():
            print(f"    {name[f]:<58} {e['time_ratio']:.4f} ± {e['time_ratio_se']:.4f}   "
                  f"{b['folders'][f]['time_ratio']:.4f} ± {b['folders'][f]['time_ratio_se']:.4f}   {repeat[name[f]]:.4f}",
                  file=sys.stderr)
    for kind, value in seeds.items():
        print(f"  seeds, {kind}: " + "; ".join(
            f"{label} " + ", ".join(f"{x:.4f}±{s:.4f}" for x, s in zip(v["ratios"], v["se"]))
            + (f" (χ²/dof {v['chi2_per_dof']:.2f})" if v["chi2_per_dof"] is not None else "")
            for label, v in value.items() if label != "rays_per_sample")
            + f"; rays per sample {value['rays_per_sample']['per_seed']}", file=sys.stderr)
    text = json.dumps(report, indent=2)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
