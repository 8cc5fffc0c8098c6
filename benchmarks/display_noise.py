"""How clean is a picture of the display lattice at N samples? Measured per scene.

The figures draw their images from the budget's display lattice (config `display`), at
its N. This renders each configured scene's reference (equal weights, the renders with
the most noise per sample in Figs. 6-9 but for badly learned weights) once on that
lattice, with one seed and --spp samples, and reports, over the pixels that see light
(luminance above 1e-3 of the 99th percentile), the median and the 90th percentile of the
per-pixel relative standard error sqrt(V_image / N) / luminance at each N of --candidates
(V_image, the jittered image's per-sample variance, does not depend on N).

    python benchmarks/display_noise.py [--budget default] [--spp 256] [--candidates 1024 2560 4096]
        [--json benchmarks/display_noise.json]

benchmarks/display_noise.json is the record that config/config.yaml's display N cites
(its command, commit, machine and date inside).
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import json
import sys

import common
import numpy as np

from localbalance import backend
from localbalance.host import machine


def main() -> None:
    p = common.parser(__doc__.splitlines()[0], scene=None)
    p.add_argument("--budget", default="default", help="the budget whose display lattice (default %(default)s)")
    p.add_argument("--spp", type=int, default=256, help="samples of the measuring render (default %(default)s)")
    p.add_argument("--candidates", type=int, nargs="+", help="N to report (default: the display's)")
    p.add_argument("--json", help="also write the numbers to this JSON file")
    args = p.parse_args()
    common.start(args)
    from localbalance.claims.results_doc import commit
    from localbalance.method.run import Configuration, run
    from localbalance.pipeline.settings import Settings

    budget = Settings.of(common.read_config()).budgets[args.budget]
    display = budget.display
    candidates = args.candidates or [display.spp]
    size = budget.film   # a square film: the benchmarks load R x R
    # every scene loaded before the thread count is set (backend.set_threads: Mitsuba
    # deadlocks reading the statue's EXR with one thread)
    scenes = {scene: common.load(common.scene_path(scene), size[0]) for scene in common.configured_scenes()}
    if args.threads is not None:
        backend.set_threads(args.threads)
    report = {"command": "benchmarks/display_noise.py " + " ".join(sys.argv[1:]), "commit": commit(common.ROOT),
              "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
              "machine": machine(), "budget": args.budget, "display": dataclasses.asdict(display), "spp": args.spp,
              "scenes": {}}
    print(f"{'scene':<18} " + " ".join(f"{'N = ' + str(n) + ': median, p90':>24}" for n in candidates))
    for scene, loaded in scenes.items():
        result = run(loaded, Configuration(spp=args.spp, max_depth=budget.max_depth, seed=1,
                                           stride=display.stride), progress=False)
        lum = result.image @ np.array([0.2126, 0.7152, 0.0722])
        lit = lum > 1e-3 * np.percentile(lum, 99)
        rows = {}
        for n in candidates:
            rel = np.sqrt(result.variance_image[lit] / n) / lum[lit]
            rows[n] = (float(np.median(rel)), float(np.percentile(rel, 90)))
        report["scenes"][scene] = {str(n): {"median": m, "p90": q} for n, (m, q) in rows.items()}
        print(f"{scene:<18} " + " ".join(f"{100 * m:>14.1f} %, {100 * q:5.1f} %" for m, q in rows.values()))
    print(f"{report['machine']}; {lit.shape[1]}x{lit.shape[0]} lattice, the reference at {args.spp} samples")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
