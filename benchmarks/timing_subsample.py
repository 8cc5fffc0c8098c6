"""Does timing fewer render samples keep the whole run's time ratio? Measured side by side.

`localbalance time` may time a configuration's render phase on n < N − K·M samples and
scale it to the whole render (method.timing.Clocked: a fixed cost per pass plus a time per
sample). Here every configuration is timed in one process both with its whole render
("full") and with renders of n samples for each n of --render-spp, each against the
reference timed the same way, interleaved (per round every mode times every run, a
configuration's modes side by side, in alternating order: method.timing.clock), after a
warm-up round. Per configuration and n: the median over rounds of T / T_ref and its
standard error (1.2533·σ/√R), and the reduced ratio over the full one, paired by round,
both as `localbalance time` scales a reduced render and by its sample count alone ("by
samples"). Prints a table and a JSON report.

The configurations are the default budget's: 32² outputs (a 32² film, or with --stride
the lattice of a larger film: --resolution 512 --stride 16), N = 8192, the reference,
newton at M = 32 and 128 with global and direct learning, and grid-reuse-pooled with the
efficiency objective, each at K = 1, 8, 16 from one learning run per round.

    python benchmarks/timing_subsample.py [--scene scenes/cornell-indirect/scene.xml]
        [--resolution 512 --stride 16] [--rounds 5] [--render-spp 256 1024] [--threads 2]
"""

from __future__ import annotations

import json
import os
import statistics
import time

import common

from localbalance.host import machine


def configurations(spp: int, max_depth: int, seed: int, ks, **lattice):
    """name -> (Configuration of the largest K, the K's timed from its learning run)."""
    from localbalance.method.run import Configuration

    runs = {"reference": (Configuration(spp=spp, max_depth=max_depth, seed=seed, **lattice), (0,))}
    for learning, M, learner, objective in (("global", 128, "newton", "variance"),
                                            ("direct", 128, "newton", "variance"),
                                            ("global", 32, "newton", "variance"),
                                            ("direct", 32, "newton", "variance"),
                                            ("global", 128, "grid-reuse-pooled", "efficiency")):
        name = f"{learning} M={M} {learner}" + (f" {objective}" if objective != "variance" else "")
        runs[name] = (Configuration(learning=learning, iterations=max(ks), learn_spp=M, spp=spp,
                                    max_depth=max_depth, seed=seed, learner=learner, objective=objective,
                                    **lattice), ks)
    return runs


def main():
    p = common.parser(__doc__.splitlines()[0], scene=common.scene_path("cornell-indirect"), resolution=32)
    p.add_argument("--stride", type=int, help="render the lattice of every S-th film pixel")
    p.add_argument("--spp", type=int, default=8192)
    p.add_argument("--iterations", type=int, nargs="+", default=[1, 8, 16])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--render-spp", type=int, nargs="+", default=[256, 1024])
    p.add_argument("--json", help="also write the report here")
    args = p.parse_args()
    variant = common.start(args)
    from localbalance.method import timing

    scene = common.load(args.scene, args.resolution, args)
    import drjit as dr

    configs = configurations(args.spp, args.max_depth, args.seed, tuple(args.iterations),
                             **({"stride": args.stride} if args.stride else {}))
    plan = {name: timing.TimedRun(config, {k: (name,) for k in ks}) for name, (config, ks) in configs.items()}
    modes = [None, *args.render_spp]                     # None: the whole render
    runs = [(mode, name) for name in plan for mode in modes]   # a configuration's modes side by side
    load, start = os.getloadavg(), time.perf_counter()
    measured, _ = timing.clock(scene, [(plan[name], mode) for mode, name in runs], args.rounds)
    per_pass = timing.fixed_costs([plan[name].config for _, name in runs], measured)
    T = {}   # (estimate, name, K) -> T of every round; estimates: "full", "n=...", "n=... by samples"
    for i, (mode, name) in enumerate(runs):
        for k, clocked in measured[i].items():
            T[(f"n={mode}" if mode else "full", name, k)] = [c.seconds(per_pass[i]) for c in clocked]
            if mode:   # scaled by the sample count alone, the fixed cost per pass with it
                T[(f"n={mode} by samples", name, k)] = [c.learn + c.render * c.full / c.rendered for c in clocked]
    estimates = list(dict.fromkeys(e for e, _, _ in T))

    rows = []
    for name, series in plan.items():
        for k in series.ks:
            ratios = {e: [t / t_ref for t, t_ref in zip(T[(e, name, k)], T[(e, "reference", 0)])]
                      for e in estimates}
            row = {"configuration": name, "K": k}
            for e in estimates:
                ratio, se = timing.median_and_error(ratios[e])
                over, over_se = timing.median_and_error([a / b for a, b in zip(ratios[e], ratios["full"])])
                row[e] = {"ratio": ratio, "se": se, "over_full": over, "over_full_se": over_se,
                          "seconds": statistics.median(T[(e, name, k)]), "rounds": ratios[e]}
            rows.append(row)
    report = {"scene": os.path.relpath(args.scene, common.ROOT), "resolution": args.resolution,
              "stride": args.stride,
              "fixed_cost_per_pass_s": dict(zip([f"{m} {n}" for m, n in runs], per_pass)),
              "spp": args.spp, "max_depth": args.max_depth, "rounds": args.rounds, "variant": variant,
              "threads": dr.thread_count(), "machine": machine(), "load_average_before": list(load),
              "load_average_after": list(os.getloadavg()), "seconds": time.perf_counter() - start, "rows": rows}

    print(f"{report['scene']}, {args.resolution}² film, stride {args.stride or 1}, N = {args.spp}, {args.rounds} rounds, {dr.thread_count()} threads, "
          f"load {load[0]:.1f} -> {os.getloadavg()[0]:.1f}; median T/T_ref ± SE, and reduced / full")
    print(f"{'configuration':<40} {'K':>3} {'full':>15}" + "".join(f" {e:>30}" for e in estimates[1:]))
    for row in rows:
        line = f"{row['configuration']:<40} {row['K']:>3} {row['full']['ratio']:7.4f} ± {row['full']['se']:.4f}"
        for e in estimates[1:]:
            line += f"  {row[e]['ratio']:6.3f}±{row[e]['se']:.3f} /full {row[e]['over_full']:5.3f}±{row[e]['over_full_se']:.3f}"
        print(line)
    text = json.dumps(report, indent=2)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
