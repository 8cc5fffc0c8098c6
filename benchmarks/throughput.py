"""Throughput of the localbalance integrator against Mitsuba's ``path``, measured side by side.

Same scene, variant, resolution, max_depth and spp; runs are interleaved and repeated, and
the medians of the ratios are reported (these machines are noisy). Targets (issue 15):
learning off ≥ 0.95 × path's samples/s; a learning sample ≤ 1.05 × a render sample.

    python benchmarks/throughput.py [--scene tests/data/cornell.xml] [--resolution 256] [--spp 64]
"""

import argparse
import json
import os
import platform
import statistics
import sys
import time

from localbalance.backend import set_variant


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default=os.path.join(here, "..", "tests", "data", "cornell.xml"))
    p.add_argument("--resolution", type=int, default=256)
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--max-depth", type=int, default=6)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--variant", default="auto")
    p.add_argument("--threads", type=int)
    args = p.parse_args()

    variant = set_variant(args.variant, args.threads)
    import drjit as dr
    import mitsuba as mi

    from localbalance.method import run as render

    scene = mi.load_file(args.scene, resx=args.resolution, resy=args.resolution)
    samples = args.resolution**2 * args.spp
    path = mi.load_dict({"type": "path", "max_depth": args.max_depth})
    K, M = 4, args.spp // 8   # learning: half the budget, so both phases are timed on many samples

    def time_path(seed):
        t0 = time.perf_counter()
        mi.render(scene, integrator=path, spp=args.spp, seed=seed)
        dr.sync_thread()
        return samples / (time.perf_counter() - t0)

    def run(seed, learning):
        config = render.Configuration(spp=args.spp, max_depth=args.max_depth, seed=seed, learning=learning,
                                      iterations=K if learning != "none" else 0,
                                      learn_spp=M if learning != "none" else 0)
        return render.run(scene, config, progress=False).stats

    time_path(0), run(0, "none"), run(0, "global")   # warm-up: compile every kernel
    throughput, learn_cost, rows = [], [], []
    for r in range(1, args.repeats + 1):
        sps_path = time_path(r)
        sps_ours = run(r, "none")["samples_per_second"]
        learned = run(r, "global")
        per_learn = learned["time_learn_s"] / (K * M)
        per_render = learned["time_render_s"] / (args.spp - K * M)
        throughput.append(sps_ours / sps_path)
        learn_cost.append(per_learn / per_render)
        rows.append({"path_samples_per_s": sps_path, "localbalance_samples_per_s": sps_ours,
                     "learning_sample_over_render_sample": per_learn / per_render})
    report = {
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.processor() or platform.platform()}",
        "variant": variant, "threads": args.threads or os.cpu_count(), "scene": os.path.basename(args.scene),
        "resolution": args.resolution, "spp": args.spp, "max_depth": args.max_depth,
        "throughput_vs_path_median": statistics.median(throughput),
        "learning_sample_cost_median": statistics.median(learn_cost),
        "runs": rows,
    }
    json.dump(report, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
