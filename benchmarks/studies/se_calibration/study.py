"""Study: does the pixel-wise standard error of a table's ε_rel predict how far one seed's
value spreads over many seeds?

A table's value of a render is the mean over its 3 seeds of the per-seed ratio ε_rel, and
its standard error is read pixel by pixel from those 3 seeds (measure/replication.py,
the delta method, Satterthwaite's degrees of freedom). Here the same renders the
pipeline's default budget makes (the 512² film's 32² lattice, N = 8192, max_depth 6,
M = 128, K = 1 and 16 of one learning series, global and direct learning, each render
with its reference of the same seed: learning none, α = 0.5, the same N) are rendered on
many seeds of the Cornell box and the statue. The spread of one seed's value over all
of them is the truth; every 3-seed subset's error (analysis.ratio_maps and
replication.ratio_over_seeds, what the tables use) predicts it, and its band (Student's t
at its degrees of freedom, 1 % per bound) should hold the mean of all the seeds.

    .venv/bin/python benchmarks/studies/se_calibration/study.py [--quick] [--seeds 48]

It records only from a tree without uncommitted changes (exit 2 otherwise), into the
package's data/studies/se_calibration/: calibration.{csv,md} (per scene, mode, K and
quantity: the predicted variance of one seed over the seeds' spread, the median of the
error's ratio, the band's coverage, the degrees of freedom), causes.{csv,md} (that ratio
taken apart: the 3-seed estimator's small-sample bias, the covariances between pixels
with a permutation test, the delta method's linearisation, the render's dependence on
its reference, the heavy pixels) and run.json (commit, date, machine, command, times).
``--quick`` renders the smoke budget's counts on a few seeds into results/ and records
nothing in the package (it runs from any tree). The renders stay in --renders
(results/studies/se_calibration/<budget>/renders, ignored by git) and are reused where
their stats.json holds the configuration asked.

Answer: docs/method.md, "Standard errors over seeds".
"""

from __future__ import annotations

import argparse
import datetime
import itertools
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(HERE.parent))
import common  # noqa: E402
import studies  # noqa: E402  (benchmarks/studies/studies.py)

from localbalance import backend  # noqa: E402
from localbalance.files.tables import Column, formatter, markdown_table  # noqa: E402
from localbalance.vocabulary import Row  # noqa: E402

OUT = ROOT / "src" / "localbalance" / "data" / "studies" / HERE.name
SCENES = ("cornell-box", "statue")
MODES = ("global", "direct")
RATE = 0.01   # the claims' false-alarm rate per bound: a two-sided 98 % band
QUANTITIES = {   # table key -> its short name in the study's tables
    Row.EPSILON_REL_PER_SAMPLE: "per sample",
    Row.EPSILON_REL_WEIGHTS: "weights",
    Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N: "at stated N",
}
REFERENCE_V = "V of the reference"   # the reference's own V, a plain mean of pixels (no ratio)
RNG_SEED = 20201009                  # random subsets, bootstrap and permutations
BOOTSTRAP = PERMUTATIONS = 2000
HEAVY = 10                           # the heaviest pixels (about 1 % of a 32² lattice)
SETS = {   # parameter set -> the pipeline budget whose counts it renders, its seeds
    "full": {"budget": "default", "seeds": 48},
    "quick": {"budget": "smoke", "seeds": 8},
}


# ---------------------------------------------------------------------------- the renders

def counts(budget_name: str) -> dict:
    """The counts of one budget of config/config.yaml that the study renders: the film and
    lattice, N, max_depth, the shown M and the first and last shown K."""
    b = yaml.safe_load(common.CONFIG.read_text())["budgets"][budget_name]
    ks = b["shown_iterations"]
    return {"budget": budget_name, "resolution": int(b["resolution"]), "stride": int(b["stride"]),
            "spp": int(b["spp"]), "max_depth": int(b["max_depth"]), "M": int(b["shown_learn_spp"]["default"]),
            "K": [int(ks[0]), int(ks[-1])]}


def folders(renders: Path, scene: str, seed: int, c: dict) -> dict:
    """{(learning, K): folder} of one scene and seed, named as the pipeline names them
    (renders/{scene}/seed{seed}/{series}[/K{K}]); K 0 for the reference."""
    from localbalance.pipeline.names import render_name

    base = renders / scene / f"seed{seed}"
    out = {("none", 0): base / render_name(2)}
    for mode in MODES:
        for k in c["K"]:
            out[mode, k] = base / render_name(2, mode, c["M"]) / f"K{k}"
    return out


def _matches(folder: Path, learning: str, k: int, seed: int, c: dict) -> bool:
    """Whether a render folder holds this configuration (a complete folder: stats.json last)."""
    try:
        s = json.loads((folder / "stats.json").read_text())
    except (OSError, ValueError):
        return False
    want = {"learning": learning, "seed": seed, "spp": c["spp"], "stride": c["stride"], "max_depth": c["max_depth"],
            "film_resolution": [c["resolution"]] * 2, "strategies": ["light", "brdf"]}
    if learning != "none":
        want |= {"iterations": k, "learn_spp": c["M"], "learner": "newton", "objective": "variance"}
    return all(s.get(key) == value for key, value in want.items()) and s.get("alpha0") == 0.5


def render_all(renders: Path, c: dict, seeds: list[int], variant: str, threads: int | None) -> dict:
    """Render what is missing: per scene and seed the reference (learning none, α = 0.5,
    N) and one learning series per mode rendering both K (run_series, as `localbalance
    render --iterations K1,K2` does); {'seconds', 'rendered', 'reused'}."""
    from localbalance.files import outputs
    from localbalance.method.run import Configuration, run_series, versions
    from localbalance.vocabulary import Stat

    t0, rendered, reused = time.perf_counter(), 0, 0
    for scene in SCENES:
        path = common.scene_path(scene)
        loaded = None
        for seed in seeds:
            wanted = folders(renders, scene, seed, c)
            todo = {key: f for key, f in wanted.items() if not _matches(f, key[0], key[1], seed, c)}
            reused += len(wanted) - len(todo)
            if not todo:
                continue
            if loaded is None:
                loaded = common.load(path, c["resolution"])
                if threads is not None:
                    backend.set_threads(threads)
            extra = {**versions(), Stat.VARIANT: variant, Stat.SCENE: os.path.abspath(path)}
            for learning in ("none", *MODES):
                ks = [0] if learning == "none" else c["K"]
                if not any((learning, k) in todo for k in ks):
                    continue
                config = Configuration(strategies=2, learning=learning, iterations=max(ks),
                                       learn_spp=c["M"] if learning != "none" else 0, weights0=(0.5, 0.5),
                                       spp=c["spp"], max_depth=c["max_depth"], seed=seed, stride=c["stride"])
                results = run_series(loaded, config, ks, progress=False)
                outputs.write(results, [str(wanted[learning, k]) for k in ks], extra)
                rendered += len(ks)
            print(f"  {scene} seed {seed}: rendered ({time.perf_counter() - t0:.0f} s)", flush=True)
    return {"seconds": time.perf_counter() - t0, "rendered": rendered, "reused": reused}


# --------------------------------------------------------------------------- the analysis

def maps(renders: Path, c: dict, seeds: list[int], scene: str, learning: str, k: int, key: str):
    """(numerators, denominators) (n, H, W) of one quantity over the seeds, by
    analysis.ratio_maps (the render paired with its reference of the same seed, which is
    also the equal weights' pool of the weights' ε_rel); the reference's own V for
    REFERENCE_V."""
    from localbalance.files.outputs import RenderFolder
    from localbalance.measure.analysis import Seed, ratio_maps

    pairs = []
    for seed in seeds:
        f = folders(renders, scene, seed, c)
        ref = RenderFolder(f["none", 0])
        if key == REFERENCE_V:
            pairs.append(ratio_maps(Row.V, Seed(ref, ref, (ref,))))
        else:
            pairs.append(ratio_maps(key, Seed(RenderFolder(f[learning, k]), ref, (ref,))))
    return np.stack([a for a, _ in pairs]), np.stack([b for _, b in pairs])


def subsets(n: int, count: int, rng: np.random.Generator) -> list[tuple[int, ...]]:
    """Every 3-seed subset of n seeds (count 0, or count at least C(n, 3)), else ``count``
    distinct random ones."""
    every = math.comb(n, 3)
    if count == 0 or count >= every:
        return list(itertools.combinations(range(n), 3))
    chosen: set[tuple[int, ...]] = set()
    while len(chosen) < count:
        chosen.add(tuple(sorted(rng.choice(n, 3, replace=False).tolist())))
    return sorted(chosen)


def _linear(a: np.ndarray, b: np.ndarray):
    """Over all the seeds: the per-seed ratios R_s, their mean R, the delta method's
    per-pixel parts u = a − R·b (n, P) and the scale P·B̄ that divides their sum."""
    n = a.shape[0]
    A, B = a.reshape(n, -1).mean(axis=1), b.reshape(n, -1).mean(axis=1)
    R_s = A / B
    R = float(R_s.mean())
    return R_s, R, (a - R * b).reshape(n, -1), a[0].size * float(B.mean())


def calibrate(a: np.ndarray, b: np.ndarray, chosen: list[tuple[int, ...]], rng: np.random.Generator) -> dict:
    """The calibration of one quantity: each subset's replication.ratio_over_seeds
    against the spread of one seed's value over all the seeds, and the factors that
    ratio is the product of (module docstring; docs/method.md)."""
    from scipy.stats import t as student_t

    from localbalance.measure.replication import ratio_over_seeds

    n = a.shape[0]
    R_s, R, u, scale = _linear(a, b)
    truth = float(R_s.var(ddof=1))                      # variance of one seed's value
    mean_all = float(R_s.mean())
    estimates = [ratio_over_seeds(a[list(s)], b[list(s)]) for s in chosen]
    se = np.array([e.se for e in estimates])
    df = np.array([e.df for e in estimates])
    values = np.array([e.value for e in estimates])
    predicted = 3 * se ** 2
    covered = np.abs(values - mean_all) <= student_t.ppf(1 - RATE, df) * se
    # the factors: predicted/truth = small-sample × between pixels × linearisation
    pixelwise = float(u.var(axis=0, ddof=1).sum()) / scale ** 2          # n·SE² of all the seeds
    linear = float((u.sum(axis=1) / scale).var(ddof=1))               # the linearised R_s' spread
    # the bootstrap over the seeds: the pixel-wise prediction of all the seeds over the truth
    boot = []
    for _ in range(BOOTSTRAP):
        i = rng.integers(0, n, n)
        Rb, _, ub, sb = _linear(a[i], b[i])
        t_b = Rb.var(ddof=1)
        if t_b > 0:
            boot.append(float(ub.var(axis=0, ddof=1).sum()) / sb ** 2 / t_b)
    boot = np.array(boot) / (pixelwise / truth)
    # the permutation test: pixels made independent (each pixel's seeds shuffled on its own)
    sums = np.array([(rng.permuted(u, axis=0).sum(axis=1) / scale).var(ddof=1) for _ in range(PERMUTATIONS)])
    # the render and its reference of the same seed: their per-pixel correlation over the seeds
    a2, b2 = a.reshape(n, -1), b.reshape(n, -1)
    cov = ((a2 - a2.mean(0)) * (b2 - b2.mean(0))).sum(0) / (n - 1)
    va, vb = a2.var(axis=0, ddof=1), b2.var(axis=0, ddof=1)
    independent = float((va + R ** 2 * vb).sum()) / scale ** 2
    heavy_vars = u.var(axis=0, ddof=1)
    top = np.argsort(heavy_vars)[::-1][:HEAVY]
    z = (u[:, top] - u[:, top].mean(0)) / u[:, top].std(0, ddof=0)
    ratio = float(predicted.mean() / truth) if truth > 0 else math.nan
    return {
        "seeds": n, "subsets": len(chosen), "value": mean_all, "sd_one_seed": math.sqrt(truth),
        "ratio": ratio,
        "ratio_lo": ratio * float(np.quantile(boot, RATE)), "ratio_hi": ratio * float(np.quantile(boot, 1 - RATE)),
        "se_ratio_median": float(np.median(np.sqrt(predicted / truth))),
        "coverage": float(covered.mean()),
        "coverage_se": math.sqrt((1 - 2 * RATE) * 2 * RATE / (n // 3)),
        "df_median": float(np.median(df)), "df_p10": float(np.quantile(df, 0.1)),
        # the causes
        "small_sample": float(predicted.mean()) / pixelwise,
        "between_pixels": pixelwise / linear,
        "between_pixels_p": float(np.mean(pixelwise / sums >= pixelwise / linear)),
        "between_pixels_null_lo": float(np.quantile(pixelwise / sums, RATE)),
        "between_pixels_null_hi": float(np.quantile(pixelwise / sums, 1 - RATE)),
        "linearisation": linear / truth,
        "pair_correlation": float(np.sum(cov) / math.sqrt(np.sum(va) * np.sum(vb))) if np.sum(vb) > 0 else math.nan,
        "without_pairing": independent / pixelwise,
        "heavy_share": float(heavy_vars[top].sum() / heavy_vars.sum()),
        "heavy_kurtosis": float((z ** 4).mean() - 3),
        "seed_kurtosis": float(((R_s - R_s.mean()) ** 4).mean() / R_s.var() ** 2 - 3),
        "truth_rel_se": math.sqrt(2 / (n - 1) + max(0.0, float(((R_s - R_s.mean()) ** 4).mean()
                                                              / R_s.var() ** 2 - 3)) / n),
    }


def stats_agree(renders: Path, c: dict, seeds: list[int]) -> float:
    """The largest relative difference, over every render and seed, between the per-seed
    ε_rel per sample of the maps (their image means' ratio, as ratio_over_seeds reads
    them) and the one of the table rows (analysis.relative_efficiency of stats.json):
    the EXR's single precision, no more."""
    from localbalance.files.outputs import RenderFolder
    from localbalance.measure.analysis import Seed, ratio_maps, relative_efficiency
    from localbalance.vocabulary import Stat

    worst = 0.0
    for scene in SCENES:
        for seed in seeds:
            f = folders(renders, scene, seed, c)
            ref = RenderFolder(f["none", 0])
            for mode in MODES:
                for k in c["K"]:
                    render = RenderFolder(f[mode, k])
                    a, b = ratio_maps(Row.EPSILON_REL_PER_SAMPLE, Seed(render, ref, (ref,)))
                    row = relative_efficiency(render, ref, Stat.EFFICIENCY_PER_SAMPLE)
                    worst = max(worst, abs(a.mean() / b.mean() / row - 1))
    return worst


def analyse(renders: Path, c: dict, seeds: list[int], count: int) -> list[dict]:
    """The rows of both tables: per scene the reference's V, then per mode, K and
    quantity; the subsets, bootstrap and permutations from one fixed RNG seed."""
    rng = np.random.default_rng(RNG_SEED)
    chosen = subsets(len(seeds), count, rng)
    rows = []
    settings = [(scene, "none", 0, REFERENCE_V) for scene in SCENES]
    settings += [(scene, mode, k, key) for scene in SCENES for mode in MODES for k in c["K"] for key in QUANTITIES]
    for scene, mode, k, key in sorted(settings, key=lambda s: (SCENES.index(s[0]), s[1] != "none")):
        a, b = maps(renders, c, seeds, scene, mode, k, key)
        row = {"scene": scene, "learning": mode, "K": k, "quantity": QUANTITIES.get(key, key),
               **calibrate(a, b, chosen, rng)}
        rows.append(row)
        print(f"  {scene} {mode} K={k} {row['quantity']}: predicted/observed {row['ratio']:.2f} "
              f"[{row['ratio_lo']:.2f}, {row['ratio_hi']:.2f}], coverage {row['coverage']:.3f}, "
              f"median df {row['df_median']:.1f}", flush=True)
    return rows


# ----------------------------------------------------------------------------- the tables

F2, F3 = formatter(".2f"), formatter(".3f")
SETTING = [Column("scene", "scene"), Column("learning", "learning"), Column("K", "K"), Column("quantity", "ε_rel")]
CALIBRATION = SETTING + [
    Column("seeds", "seeds"), Column("subsets", "3-seed subsets"), Column("value", "mean", F3),
    Column("sd_one_seed", "SD of one seed", formatter(".4f")),
    Column("ratio", "3·SE² / seeds' variance", F2), Column("ratio_lo", "98 % bootstrap, low", F2),
    Column("ratio_hi", "high", F2), Column("se_ratio_median", "median √3·SE / SD", F2),
    Column("coverage", "coverage of the 98 % band", F3), Column("coverage_se", "± (binomial, n/3 subsets)", F3),
    Column("df_median", "median df", formatter(".1f")), Column("df_p10", "df, 10th percentile", formatter(".1f")),
]
CAUSES = SETTING + [
    Column("ratio", "3·SE² / seeds' variance", F2), Column("small_sample", "3 seeds / all seeds", F3),
    Column("between_pixels", "Σ var / var Σ", F2), Column("between_pixels_p", "p (pixels independent)", F3),
    Column("between_pixels_null_lo", "98 % if independent, low", F2), Column("between_pixels_null_hi", "high", F2),
    Column("linearisation", "linear / exact", F3), Column("pair_correlation", "corr(ref, render)", F2),
    Column("without_pairing", "unpaired / paired", F2), Column("heavy_share", f"share of top {HEAVY} pixels", F2),
    Column("heavy_kurtosis", "their excess kurtosis", formatter(".1f")),
    Column("seed_kurtosis", "R_s excess kurtosis", formatter(".1f")),
    Column("truth_rel_se", "rel. SE of seeds' variance", F2),
]


def write(rows: list[dict], columns: list[Column], stem: Path, caption: str) -> None:
    import csv
    import io

    from localbalance.files.atomic import write_text

    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([col.key for col in columns])
    writer.writerows([[repr(r[col.key]) if isinstance(r[col.key], float) else r[col.key] for col in columns]
                      for r in rows])
    write_text(f"{stem}.csv", buf.getvalue())
    write_text(f"{stem}.md", f"{caption}\n\n" + "\n".join(markdown_table(rows, columns)) + "\n")


# ---------------------------------------------------------------------------------- main

def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help="the smoke budget's counts on a few seeds, into results/ (records nothing in the package)")
    parser.add_argument("--seeds", type=int, help="seeds 1..n (default: 48, or 8 with --quick)")
    parser.add_argument("--subsets", type=int, default=0,
                        help="random 3-seed subsets (fixed RNG seed); 0: all of them (default)")
    parser.add_argument("--renders", type=Path, help="the render folders' root (default results/studies/"
                                                     "se_calibration/<budget>/renders)")
    parser.add_argument("--variant", default=backend.VARIANTS[0], choices=backend.VARIANTS)
    parser.add_argument("--threads", type=int, help="Dr.Jit's threads (default: all cores)")
    args = parser.parse_args(argv)
    command = " ".join(["benchmarks/studies/se_calibration/study.py", *(argv if argv is not None else sys.argv[1:])])
    preset = SETS["quick" if args.quick else "full"]
    c = counts(preset["budget"])
    n = args.seeds or preset["seeds"]
    if n < 6:
        print("study.py: --seeds must be at least 6 (3-seed subsets against the rest)", file=sys.stderr)
        return 2
    seeds = list(range(1, n + 1))
    commit = None if args.quick else studies.clean_commit(ROOT)   # exit 2 on a changed tree
    base = ROOT / "results" / "studies" / HERE.name / c["budget"]
    renders = args.renders or base / "renders"
    out = base if args.quick else OUT
    started = datetime.datetime.now(datetime.timezone.utc)
    t0 = time.perf_counter()
    variant = backend.set_variant(args.variant)
    print(f"rendering {len(SCENES)} scenes x {n} seeds x (reference, {'/'.join(MODES)} at K = "
          f"{' and '.join(map(str, c['K']))}) into {renders}", flush=True)
    render = render_all(renders, c, seeds, variant, args.threads)
    t1 = time.perf_counter()
    print(f"analysing ({render['rendered']} folders rendered, {render['reused']} reused)", flush=True)
    rows = analyse(renders, c, seeds, args.subsets)
    agree = stats_agree(renders, c, seeds)
    t2 = time.perf_counter()
    if not args.quick and studies.clean_commit(ROOT) != commit:
        print("study.py: refused to record: HEAD moved while the study ran", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    where = (f"{c['resolution']}² film, stride {c['stride']}, N = {c['spp']}, max_depth {c['max_depth']}, "
             f"M = {c['M']}, seeds 1-{n}")
    write(rows, CALIBRATION, out / "calibration",
          f"The pixel-wise standard error of 3 seeds against the spread over {n} seeds ({where}); "
          f"benchmarks/studies/{HERE.name}/study.py")
    write(rows, CAUSES, out / "causes",
          f"The predicted over the observed variance of one seed, taken apart ({where}); "
          f"benchmarks/studies/{HERE.name}/study.py")
    from localbalance.claims.results_doc import commit as described_commit
    from localbalance.host import machine

    record = {
        "commit": commit or described_commit(ROOT), "date": started.strftime("%Y-%m-%d %H:%M UTC"),
        "machine": machine(), "command": command, "variant": variant, "counts": c, "seeds": seeds,
        "subsets": "all" if args.subsets == 0 else f"{args.subsets} random (numpy default_rng({RNG_SEED}))",
        "bootstrap": BOOTSTRAP, "permutations": PERMUTATIONS, "rate_per_bound": RATE,
        "seconds": {"render": round(t1 - t0, 1), "analysis": round(t2 - t1, 1), "total": round(t2 - t0, 1)},
        "folders": {"rendered": render["rendered"], "reused": render["reused"]},
        "maps_against_stats": f"per-seed ε_rel per sample of the maps and of stats.json agree within {agree:.1e}",
    }
    from localbalance.files.atomic import write_text

    write_text(out / "run.json", json.dumps(record, indent=2, ensure_ascii=False) + "\n")
    print(f"wrote {out} in {t2 - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
