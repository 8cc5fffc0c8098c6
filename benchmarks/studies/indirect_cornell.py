"""Why the rebuilt indirect Cornell box gains less than the supplemental's: one change at a time.

Question: global learning's ε_rel per sample on the rebuilt indirect Cornell box was
149–153 % against the supplemental's 201–206 % (README.md of b7f7e51); which difference
moves it: next-event estimation at the deeper vertices, or the size of the reversed light?

Answer, recorded in README.md by b7f7e51 ("Measured"; its code is that of 49e153d, as
b7f7e51 changed only READMEs), measured on "this project's 2-core x86-64 development
machine (llvm_ad_rgb, 2 threads), whose cores other jobs shared at times", at 32²,
N = 8192, M = 128, K = 8, 2 seeds: the light's area ×¼ at the same power gives 216 ± 1 %,
×4 gives 129 %; BSDF sampling alone at the deeper vertices gives 108 ± 4 %. "The rebuilt
light's size is the measured lever." No later run is recorded (0853758 took the numbers out
of the README); the light's height is benchmarks/studies/indirect_light/study.py's question.

    .venv/bin/python benchmarks/studies/indirect_cornell.py [--resolution 64] [--spp 2048] [--learn-spp 128]
        [--iterations 8] [--seeds 1 2] [--max-depth 6]

(the answer above: --resolution 32 --spp 8192). It reports global learning's ε_rel per
sample, 1/(V·N) with eq. 2's V, over the reference (α = 0.5) of the same seed, mean ±
standard error over seeds, for the scene as built and with one thing changed: deeper
vertices without next-event estimation (BSDF sampling only), or the light's area scaled
(its radiance scaled inversely, so that its power stays). Prints a JSON report.
"""

import json
import os
import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/, for common
import common  # noqa: E402

SCENE = common.scene_path("cornell-indirect")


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
    p = common.parser(__doc__.splitlines()[0], scene=None)
    p.add_argument("--spp", type=int, default=2048)
    p.add_argument("--learn-spp", type=int, default=128)
    p.add_argument("--iterations", type=int, default=8)
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    args = p.parse_args()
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
    json.dump(report, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
