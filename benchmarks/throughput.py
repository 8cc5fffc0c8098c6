"""Throughput of the localbalance integrator against Mitsuba's ``path``, measured side by side.

Same scene, variant, resolution, max_depth and spp; runs are interleaved and repeated, and
the medians of the ratios are reported with their spread (these machines are noisy: on a
2-core VM one round's ratio ranged from 0.80 to 1.13, so 3 rounds could not tell 0.95 from
0.85, and 9 are the default). Targets: learning off ≥ 0.95 × path's samples/s;
a learning sample ≤ 1.05 × a render sample.

    python benchmarks/throughput.py [--scene tests/data/cornell.xml] [--resolution 256] [--spp 64]
"""

import json
import os
import statistics
import sys

import common

from localbalance.host import machine


def main():
    p = common.parser(__doc__.splitlines()[0], scene=str(common.ROOT / "tests" / "data" / "cornell.xml"),
                      resolution=256)
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--repeats", type=int, default=9)
    args = p.parse_args()
    variant = common.start(args)
    import mitsuba as mi

    from localbalance.method import run as render

    scene = common.load(args.scene, args.resolution, args)
    samples = args.resolution**2 * args.spp
    path = mi.load_dict({"type": "path", "max_depth": args.max_depth})
    K, M = 4, args.spp // 8   # learning: half the budget, so both phases are timed on many samples

    def time_path(seed):
        return samples / common.seconds(lambda: mi.render(scene, integrator=path, spp=args.spp, seed=seed))[0]

    def run(seed, learning):
        config = render.Configuration(spp=args.spp, max_depth=args.max_depth, seed=seed, learning=learning,
                                      iterations=K if learning != "none" else 0,
                                      learn_spp=M if learning != "none" else 0)
        return render.run(scene, config, progress=False).stats

    runs = common.interleaved({"path": time_path, "none": lambda r: run(r, "none"),
                               "global": lambda r: run(r, "global")}, args.repeats)
    rows = [{"path_samples_per_s": sps_path, "localbalance_samples_per_s": ours["samples_per_second"],
             "learning_sample_over_render_sample": (learned["time_learn_s"] / (K * M))
             / (learned["time_render_s"] / (args.spp - K * M))}
            for sps_path, ours, learned in zip(runs["path"], runs["none"], runs["global"])]
    throughput = [r["localbalance_samples_per_s"] / r["path_samples_per_s"] for r in rows]
    cost = [r["learning_sample_over_render_sample"] for r in rows]
    report = {
        "machine": machine(),
        "variant": variant, "threads": args.threads or os.cpu_count(), "scene": os.path.basename(args.scene),
        "resolution": args.resolution, "spp": args.spp, "max_depth": args.max_depth,
        "throughput_vs_path_median": statistics.median(throughput),
        "learning_sample_cost_median": statistics.median(cost),
        "spread (median [min, max])": {"throughput_vs_path": common.median_spread(throughput),
                                       "learning_sample_cost": common.median_spread(cost)},
        "runs": rows,
    }
    json.dump(report, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
