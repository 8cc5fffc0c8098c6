"""The pixel-wise standard error of the figures' tables against real renders: many seeds
of the Cornell box at tiny counts, each render with its reference of the same seed, read
by analysis.table_rows as the pipeline reads them. The spread of one seed's ε_rel per
sample over all the seeds is the truth that 3-seed subsets' errors must not fall short
of (benchmarks/studies/se_calibration/study.py measures it at the default budget's
counts; docs/method.md, "Standard errors over seeds")."""

import math

import numpy as np
import pytest
from scipy.stats import t as student_t

from localbalance.files import outputs
from localbalance.files.scenes import load_scene
from localbalance.measure.analysis import MeasuredRender, table_rows
from localbalance.method.run import Configuration, run_series
from localbalance.pipeline.settings import ROOT
from localbalance.vocabulary import Row

SCENE = str(ROOT / "scenes" / "cornell-box" / "scene.xml")
FILM, STRIDE, N, M, KS, MAX_DEPTH = 64, 2, 64, 8, (1, 2), 5   # the smoke budget's counts, on a 32² lattice
SEEDS = range(1, 41)
SUBSETS = 100
RATE = 0.01            # the claims' false-alarm rate per bound (a 98 % band)
VALIDATION = 6.3e-5    # the validation's rate: the z test plays no part here


@pytest.fixture(scope="module")
def specs(tmp_path_factory):
    """{K: [MeasuredRender of each seed]}: per seed the reference (learning none, α = 0.5,
    N) and one global learning series rendering both K, written by outputs.write as the
    CLI writes them; the reference also stands for the equal weights and the ground truth."""
    root = tmp_path_factory.mktemp("calibration")
    scene = load_scene(SCENE, (FILM, FILM))
    out = {k: [] for k in KS}
    for seed in SEEDS:
        reference = str(root / f"seed{seed}" / "s2-none")
        outputs.write(run_series(scene, Configuration(spp=N, max_depth=MAX_DEPTH, seed=seed, stride=STRIDE), [0],
                                 progress=False), [reference])
        config = Configuration(learning="global", iterations=max(KS), learn_spp=M, spp=N, max_depth=MAX_DEPTH,
                               seed=seed, stride=STRIDE)
        folders = [str(root / f"seed{seed}" / "s2-global-M8" / f"K{k}") for k in KS]
        outputs.write(run_series(scene, config, KS, progress=False), folders)
        for k, folder in zip(KS, folders):
            out[k].append(MeasuredRender("cornell-box", f"s2-global-M8-K{k}", seed, folder, reference, [reference],
                                         reference, None, None))
    return out


def calibration(specs, rng):
    """Over random 3-seed subsets (``rng``) of the seeds' renders: the mean of 3·SE² (the
    predicted variance of one seed's ε_rel per sample, from analysis.table_rows'
    summarised row) over the seeds' spread of it (their table rows' values), and the share
    of bands ± t_{0.99, df}·SE that hold the mean over all the seeds."""
    values = np.array([r[Row.EPSILON_REL_PER_SAMPLE] for r in table_rows(specs, VALIDATION, summarised=False)])
    truth, mean = values.var(ddof=1), values.mean()
    predicted, covered = [], []
    for _ in range(SUBSETS):
        chosen = sorted(rng.choice(len(specs), 3, replace=False))
        (row,) = table_rows([specs[i] for i in chosen], VALIDATION, summarised=True)
        se, df = row[Row.EPSILON_REL_PER_SAMPLE + Row.SE], row[Row.EPSILON_REL_PER_SAMPLE + Row.DF]
        predicted.append(3 * se ** 2)
        covered.append(abs(row[Row.EPSILON_REL_PER_SAMPLE] - mean) <= student_t.ppf(1 - RATE, df) * se)
    return float(np.mean(predicted) / truth), float(np.mean(covered))


@pytest.mark.slow
def test_three_seeds_do_not_under_predict_the_spread_of_many(specs):
    """Over 100 3-seed subsets of 40 seeds, per K: the predicted variance of one seed's
    ε_rel per sample is at least half the seeds' spread of it (an SE short by √2 or
    more fails), and the 98 % bands hold the mean of all the seeds no less often than
    98 % less three binomial SEs (over the 13 disjoint subsets the seeds make).

    Caught: the SE halved (ratio 0.32); the pixels' summed variances divided by the
    seeds' count twice, an SE short by √3 (ratio 0.43)."""
    rng = np.random.default_rng(20201009)
    for k in KS:
        ratio, covered = calibration(specs[k], rng)
        assert ratio >= 0.5, f"K = {k}: 3·SE² is {ratio:.2f} of the seeds' variance"
        assert covered >= 1 - 2 * RATE - 3 * math.sqrt((1 - 2 * RATE) * 2 * RATE / (len(SEEDS) // 3)), \
            f"K = {k}: the 98 % bands hold the mean of all the seeds in {covered:.0%} of the subsets"
