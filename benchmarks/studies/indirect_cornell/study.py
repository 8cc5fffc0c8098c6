"""Study: which difference of the rebuilt indirect Cornell box moves global learning's
gain, its light's size or next-event estimation at the deeper vertices? One change at a
time (README.md beside this file gives the question and the answer).

    .venv/bin/python benchmarks/studies/indirect_cornell/study.py [--record]

It renders the scene as built, with one thing changed each time: deeper vertices without
next-event estimation (BSDF sampling only), or the light's area scaled ×¼ and ×4 (its
radiance scaled inversely, so that its power stays). For each, global learning's ε_rel
per sample, 1/(V·N) with eq. 2's V, over the reference (α = 0.5) of the same seed, mean
± standard error over the seeds, at the counts of COUNTS (the options change them).
``--record`` writes run.json beside this file (the commit, which must be clean, the
machine, the command, the counts, the cases); without it, the report goes to stdout only.
"""

import json
import os
import re
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))   # common
sys.path.insert(0, str(HERE.parent))           # studies
import common  # noqa: E402
import studies  # noqa: E402  (benchmarks/studies/studies.py)

SCENE = common.scene_path("cornell-indirect")
# a 32² film (the default budget's count of pixels, not the footprint of its 512² film's
# 32² lattice), the default budget's N and M, K = 8, 3 seeds
COUNTS = {"resolution": 32, "spp": 8192, "learn_spp": 128, "iterations": 8, "seeds": [1, 2, 3]}


def scaled_light(text: str, area: float) -> str:
    """The scene XML with the emitter's rectangle scaled by ``area`` and its radiance by 1/area."""
    shape = re.search(r'<shape type="rectangle"[^>]*>(?:(?!</shape>).)*<emitter.*?</shape>', text, re.S)
    block = shape.group(0)
    m = re.search(r'<matrix value="([^"]+)"', block)
    v = [float(x) for x in m.group(1).split()]
    s = area ** 0.5
    for row in range(3):          # scale the rectangle's two local axes (columns 0 and 1)
        v[4 * row] *= s
        v[4 * row + 1] *= s
    block2 = block.replace(m.group(0), '<matrix value="' + " ".join(f"{x:g}" for x in v) + '"')
    r = re.search(r'<rgb name="radiance" value="([^"]+)"', block2)
    rad = ", ".join(f"{float(x) / area:g}" for x in r.group(1).split(","))
    block2 = block2.replace(r.group(0), f'<rgb name="radiance" value="{rad}"')
    return text.replace(block, block2)


def main():
    p = common.parser(__doc__.splitlines()[0], scene=None, resolution=COUNTS["resolution"])
    p.add_argument("--spp", type=int, default=COUNTS["spp"])
    p.add_argument("--learn-spp", type=int, default=COUNTS["learn_spp"])
    p.add_argument("--iterations", type=int, default=COUNTS["iterations"])
    p.add_argument("--seeds", type=int, nargs="+", default=COUNTS["seeds"])
    p.add_argument("--record", action="store_true", help="write run.json beside this file (needs a clean commit)")
    args = p.parse_args()
    commit = studies.clean_commit(ROOT) if args.record else None   # exit 2 on a changed tree
    started = studies.now()
    variant = common.start(args)

    from localbalance.method import run as render

    text = open(SCENE, encoding="utf-8").read()
    cases = {"as built": (text, True), "deeper vertices: BSDF sampling only": (text, False)}
    for area in (0.25, 4.0):
        cases[f"light area x{area:g}"] = (scaled_light(text, area), True)
    report = {"resolution": args.resolution, "spp": args.spp, "learn_spp": args.learn_spp,
              "iterations": args.iterations, "max_depth": args.max_depth, "seeds": args.seeds,
              "variant": variant, "cases": {}}
    for name, (xml, next_event) in cases.items():
        with tempfile.NamedTemporaryFile("w", suffix=".xml", delete=False) as f:  # no assets
            f.write(xml)
        try:
            scene = common.load(f.name, args.resolution, args)
        finally:
            os.remove(f.name)
        gains, V_ref = [], []
        for seed in args.seeds:
            stats = {}
            for learning in ("none", "global"):
                config = render.Configuration(learning=learning, spp=args.spp, max_depth=args.max_depth,
                                              seed=seed, iterations=args.iterations if learning != "none" else 0,
                                              learn_spp=args.learn_spp if learning != "none" else 0)
                integrator = render.make_integrator(config, next_event=next_event)
                stats[learning] = render.run(scene, config, progress=False, integrator=integrator).stats
            gains.append(stats["global"]["efficiency_per_sample"] / stats["none"]["efficiency_per_sample"])
            V_ref.append(stats["none"]["variance"])
        gain, se = map(float, common.mean_se(gains))
        report["cases"][name] = {"epsilon_rel_per_sample": gain, "se": se,
                                 "V_reference": float(common.mean_se(V_ref)[0])}
        print(f"{name}: {gain:.3f} ± {se:.3f}", file=sys.stderr)
    if args.record:
        from localbalance.host import machine

        if studies.clean_commit(ROOT) != commit:
            print("study.py: refused to record: HEAD moved while the study ran", file=sys.stderr)
            sys.exit(2)
        report = {"commit": commit, "date": started, "machine": machine(),
                  "command": "benchmarks/studies/indirect_cornell/study.py " + " ".join(sys.argv[1:]), **report}
        (HERE / "run.json").write_text(json.dumps(report, indent=2) + "\n")
    json.dump(report, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
