"""The measurements of the pipeline (docs/method.md §3) on render folders written by
outputs.write with known values, checked against values worked out by hand."""

import json
import math

import numpy as np
import pytest

from localbalance.files.outputs import RenderFolder, Result, write
from localbalance.measure.analysis import (MeasuredRender, efficiency_map, mean_weights, pooled_variance,
                                           table_row, table_rows, time_ratio, TimeRatio, with_time_ratio, z_score,
                                           z_threshold)
from localbalance.measure.metrics import luminance_weights
from localbalance.files.materials import material_rows
from localbalance.files.tables import Column, read_table, write_table
from localbalance.measure.columns import NOT_TIMED, SUMMARY_COLUMNS, VALIDATION_COLUMNS
from localbalance.vocabulary import Row, Stat


def make_render(path, luminance, variance, spp, time_s=1.0, learning="none", rays=3.0, seed=1,
                V_render=None, weights=None):
    """A render folder written by outputs.write: a grey image of this luminance, both
    variances equal (so N·Var(pixel mean) = variance), stats of one seed; its standard
    error that of 16 independent pixels, sqrt(Σ variance / N) / 16."""
    lum = np.broadcast_to(np.asarray(luminance, dtype=np.float32), (4, 4))
    var = np.broadcast_to(np.asarray(variance, dtype=np.float64), (4, 4))
    V = float(var.mean())
    stats = {Stat.MEAN_LUMINANCE: float(lum.mean()), Stat.STANDARD_ERROR: math.sqrt(var.sum() / spp) / 16,
             Stat.V: V, Stat.V_IMAGE: V, Stat.V_RENDER: V if V_render is None else V_render,
             Stat.JOB_CLOCK: time_s, Stat.N: spp, Stat.N_IMAGE: spp,
             Stat.EFFICIENCY_JOB_CLOCK: 1 / (V * time_s), Stat.EFFICIENCY_PER_SAMPLE: 1 / (V * spp),
             Stat.EFFICIENCY_IMAGE_JOB_CLOCK: 1 / (V * time_s), Stat.EFFICIENCY_IMAGE_PER_SAMPLE: 1 / (V * spp),
             Stat.LEARNING: learning, Stat.M: 0 if learning == "none" else 8, Stat.K: 0 if learning == "none" else 2,
             Stat.STRATEGIES: ["light", "brdf"], Stat.ALPHA0: 0.5, Stat.SEED: seed, Stat.LEARNER: "newton",
             Stat.OBJECTIVE: "variance", Stat.FILM_RESOLUTION: [16, 16], Stat.STRIDE: 4, Stat.RAYS_PER_SAMPLE: rays,
             Stat.LEARNING_IN_IMAGE: True}
    rgb = np.repeat(lum[..., None], 3, axis=-1) / luminance_weights().sum()
    w = np.zeros((4, 4, 0)) if weights is None else np.broadcast_to(np.asarray(weights, np.float32), (4, 4, 2))
    history = np.zeros((0, 4, 4, 0)) if weights is None else np.stack([np.full((4, 4, 2), 0.5), w])
    write([Result(rgb, var, var, w, history, ("light", "brdf") if weights is not None else (), stats,
                  variance_render=var * (stats[Stat.V_RENDER] / V))], [str(path)])
    return RenderFolder(path)


def test_z_score_uses_both_standard_errors(tmp_path):
    gt = make_render(tmp_path / "gt", 1.0, 16.0, 1024)
    r = make_render(tmp_path / "r", 1.1, 64.0, 256)
    se_r = math.sqrt(16 * 64.0 / 256) / 16  # sqrt(sum s^2 / N) / pixels
    se_gt = math.sqrt(16 * 16.0 / 1024) / 16
    assert z_score(r, gt) == pytest.approx(0.1 / math.hypot(se_r, se_gt), rel=1e-5)


def test_threshold_of_the_false_alarm_rate():
    assert z_threshold(6.3e-5) == pytest.approx(4.0, abs=0.01)
    assert z_threshold(0.05) == pytest.approx(1.96, abs=0.01)


def test_per_pixel_efficiency(tmp_path):
    ref = make_render(tmp_path / "ref", 1.0, [[2.0] * 4] * 3 + [[0.0] * 4], 64, 2.0)
    r = make_render(tmp_path / "r", 1.0, 1.0, 64, 3.0)
    eff = efficiency_map(r, ref)
    np.testing.assert_allclose(eff[:3], 2.0)   # per sample: s²_ref / s², the clocks play no part
    assert np.isnan(eff[3]).all()  # no signal in the reference: no efficiency


def test_table_row_has_the_values_worked_out_by_hand(tmp_path):
    """A render of half the reference's V, 2 rays per sample against 3, the job's clock 4x
    the reference's, its final render's V a quarter, 0.02 above the ground truth's mean.
    Caught: ε_rel with rays as the cost taking rays / rays_ref (0.67 x instead of 1.5 x)."""
    gt = make_render(tmp_path / "gt", 1.0, 1.0, 4096)
    ref = make_render(tmp_path / "ref", 1.0, 2.0, 64, time_s=1.0, rays=3.0)
    r = make_render(tmp_path / "r", 1.02, 1.0, 64, time_s=4.0, learning="global", rays=2.0, V_render=0.5)
    row = table_row(r, ref, gt, 6.3e-5, V_equal=2.0)
    assert row[Row.EPSILON_REL_PER_SAMPLE] == pytest.approx(2.0)
    assert row[Row.EPSILON_REL_IMAGE_PER_SAMPLE] == pytest.approx(2.0)
    assert row[Row.EPSILON_REL_WEIGHTS] == pytest.approx(4.0)       # V_ref / V_render
    # at N = 32768: the 64 samples keep V = 1, the other 32704 have V_render = 0.5
    assert row[Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N] == pytest.approx(2.0 * 32768 / (64 + 32704 * 0.5))
    assert row[Row.EPSILON_REL_RAYS] == pytest.approx(2.0 * 3.0 / 2.0)
    assert row[Row.EPSILON_REL_JOB_CLOCK] == pytest.approx(2.0 / 4.0)
    se = math.hypot(math.sqrt(16 * 1.0 / 64) / 16, math.sqrt(16 * 1.0 / 4096) / 16)
    assert row[Row.Z] == pytest.approx(0.02 / se, rel=1e-3) and row[Row.VALID]
    assert (row[Row.FILM], row[Row.STRIDE], row[Row.LEARNER], row[Row.M], row[Row.K]) == (16, 4, "newton", 8, 2)
    biased = make_render(tmp_path / "b", 1.5, 1.0, 64, learning="global")
    row = table_row(biased, ref, gt, 6.3e-5, V_equal=2.0)
    assert not row[Row.VALID] and row[Row.Z] > 4


def test_a_missing_stats_key_is_an_error(tmp_path):
    """Caught: a learned render without its learner read as Newton (the old default)."""
    gt = make_render(tmp_path / "gt", 1.0, 1.0, 4096)
    ref = make_render(tmp_path / "ref", 1.0, 1.0, 64)
    r = make_render(tmp_path / "r", 1.0, 1.0, 64, learning="global")
    stats = json.loads((tmp_path / "r/stats.json").read_text())
    del stats[Stat.LEARNER]
    (tmp_path / "r/stats.json").write_text(json.dumps(stats))
    with pytest.raises(KeyError, match=Stat.LEARNER):
        table_row(RenderFolder(tmp_path / "r"), ref, gt, 6.3e-5, V_equal=1.0)
    assert r is not None


def test_summary_reads_the_error_pixel_by_pixel_and_the_timing_combines_it(tmp_path):
    """Three seeds of ε_rel per sample 1.6, 1.4, 1.5 (seeds 1, 2, 3, listed 3, 1, 2),
    the reference's V 2 in every pixel of a 4x4 image and the render's 2/ε_rel: the seeds'
    deviation u = N·(2 − R·v_s) is the same in each pixel, so Var(R_s) = 16·s²_u / (16·N·v̄)²
    with Satterthwaite's 16·2 = 32 degrees of freedom; the seeds after the first (1.4, 1.5)
    alike. Over a time ratio of 1.2 ± 0.024 of 5 rounds: timed ε_rel 1.25, the relative
    errors in quadrature, Welch–Satterthwaite's degrees of freedom. Caught: the held-out
    mean over the seeds after the first listed (not the first seed), the timed error over
    the seeds alone."""
    gt = make_render(tmp_path / "gt", 1.0, 1.0, 4096)
    specs = []
    for seed, e in ((3, 1.5), (1, 1.6), (2, 1.4)):
        make_render(tmp_path / f"ref{seed}", 1.0, 2.0, 64, seed=seed)
        make_render(tmp_path / f"r{seed}", 1.0, 2.0 / e, 64, learning="global", seed=seed)
        specs.append(MeasuredRender("s", "s2-global-M8-K2", seed, str(tmp_path / f"r{seed}"), str(tmp_path / f"ref{seed}"),
                                    [str(tmp_path / f"ref{seed}")], str(gt.path), None, None))
    (row,) = table_rows(specs, 6.3e-5, summarised=True)

    def pixelwise(values):
        R = np.mean(values)
        v = 2.0 / np.asarray(values)
        u = 64 * (2.0 - R * v)
        return math.sqrt(16 * u.var(ddof=1) / len(values)) / (16 * 64 * v.mean())

    se = pixelwise([1.6, 1.4, 1.5])
    assert row[Row.EPSILON_REL_PER_SAMPLE] == pytest.approx(1.5) and row[Row.SEEDS] == 3
    assert row[Row.EPSILON_REL_PER_SAMPLE + Row.SE] == pytest.approx(se, rel=1e-5)
    assert row[Row.EPSILON_REL_PER_SAMPLE + Row.DF] == pytest.approx(32)
    held = Row.EPSILON_REL_PER_SAMPLE + Row.HELD_OUT
    assert row[held] == pytest.approx(1.45)
    assert row[held + Row.SE] == pytest.approx(pixelwise([1.4, 1.5]), rel=1e-5)
    assert row[held + Row.DF] == pytest.approx(16)
    assert row[Row.T_JOB_CLOCK + Row.DF] == 2 and Row.SEED not in row   # a clock: the seeds' spread
    timed = with_time_ratio(row, TimeRatio(1.2, 0.024, 4))
    errors = (se / 1.5, 0.02)
    assert timed[Row.EPSILON_REL] == pytest.approx(1.25) and timed[Row.TIMED]
    assert timed[Row.EPSILON_REL + Row.SE] == pytest.approx(1.25 * math.hypot(*errors), rel=1e-5)
    assert timed[Row.EPSILON_REL + Row.DF] == pytest.approx(
        sum(e * e for e in errors) ** 2 / (errors[0] ** 4 / 32 + errors[1] ** 4 / 4), rel=1e-4)
    untimed = with_time_ratio(row, None)
    assert untimed[Row.EPSILON_REL] is None and untimed[Row.TIME_RATIO] is None and not untimed[Row.TIMED]
    assert untimed[Row.EPSILON_REL + Row.DF] is None


def test_time_ratio_of_a_folder_and_of_a_folder_it_did_not_time():
    """Caught: the ratio's degrees of freedom taken as the rounds (not the rounds less one)."""
    timing = {"rounds": 5, "folders": {"results/a/K8": {"time_ratio": 1.1, "time_ratio_se": 0.01}}}
    assert time_ratio(timing, "results/a//K8") == TimeRatio(1.1, 0.01, 4)
    with pytest.raises(KeyError, match="no folder 'results/b'"):
        time_ratio(timing, "results/b")


def test_the_equal_weights_pool_by_samples(tmp_path):
    """V 2 at N 64 and V 4 at N 192: (64·2 + 192·4) / 256 = 3.5. Caught: the plain mean (3.0)."""
    refs = [make_render(tmp_path / "a", 1.0, 2.0, 64), make_render(tmp_path / "b", 1.0, 4.0, 192)]
    assert pooled_variance(refs) == pytest.approx(3.5)
    with pytest.raises(ValueError, match="no render of the equal weights"):
        pooled_variance([])


def test_table_rows_of_a_figure_read_the_timing(tmp_path):
    """Two seeds of one render and its reference, timed on the first seed's folder; the
    weights' ε_rel against both equal-weight renders of the seed, pooled (N 64 and 192)."""
    gt = make_render(tmp_path / "gt", 1.0, 1.0, 4096)
    specs = []
    for seed in (1, 2):
        make_render(tmp_path / f"ref{seed}", 1.0, 2.0, 64, seed=seed)
        make_render(tmp_path / f"big{seed}", 1.0, 4.0, 192, seed=seed)
        make_render(tmp_path / f"r{seed}", 1.0, 1.0 + 0.5 * (seed - 1), 64, learning="global", seed=seed)
    timing = tmp_path / "timing.json"
    timing.write_text(json.dumps({"rounds": 5, "folders": {str(tmp_path / "ref1"): {"time_ratio": 1.0, "time_ratio_se": 0.0},
                                              str(tmp_path / "r1"): {"time_ratio": 2.0, "time_ratio_se": 0.1}}}))
    for name, folder in (("s2-none", "ref"), ("s2-global-M8-K2", "r")):
        for seed in (1, 2):
            specs.append(MeasuredRender("box", name, seed, str(tmp_path / f"{folder}{seed}"), str(tmp_path / f"ref{seed}"),
                                        [str(tmp_path / f"{f}{seed}") for f in ("ref", "big")], str(gt.path),
                                        str(timing), str(tmp_path / f"{folder}1")))
    ref, learned = table_rows(specs, 6.3e-5, summarised=True)
    assert ref[Row.REFERENCE] and ref[Row.EPSILON_REL] == 1.0 and ref[Row.TIME_RATIO] == 1.0
    per_sample = (2.0 + 2.0 / 1.5) / 2
    assert learned[Row.EPSILON_REL_PER_SAMPLE] == pytest.approx(per_sample)
    assert learned[Row.EPSILON_REL] == pytest.approx(per_sample / 2.0)
    assert learned[Row.EPSILON_REL_WEIGHTS] == pytest.approx((3.5 + 3.5 / 1.5) / 2)
    assert ref[Row.EPSILON_REL_WEIGHTS] == pytest.approx(3.5 / 2.0)
    assert len(table_rows(specs, 6.3e-5, summarised=False)) == 4


def test_mean_weights_over_a_mask():
    history = np.zeros((3, 2, 2, 2))
    history[..., 1] = np.arange(3)[:, None, None]
    history[:, 0, 0, 1] = 9  # outside the mask
    mask = np.array([[False, True], [True, True]])
    np.testing.assert_allclose(mean_weights(history, mask)[:, 1], [0, 1, 2])


def _summary_row(**values):
    row = ({c.key: 0.5 for c in SUMMARY_COLUMNS} | {c.key + Row.SE: 0.01 for c in SUMMARY_COLUMNS if c.se}
           | {c.key + Row.DF: 2.0 for c in SUMMARY_COLUMNS if c.df})
    return row | {Row.SCENE: "statue", Row.NAME: "s2-none", Row.LEARNING: "none", Row.REFERENCE: True,
                  Row.VALID: True} | values


def test_tables_round_trip_in_three_formats(tmp_path):
    rows = [_summary_row(), _summary_row(**{Row.NAME: "s2-global-M8-K2-a0.1", Row.EPSILON_REL: None,
                                            Row.EPSILON_REL + Row.SE: None, Row.EPSILON_REL_IMAGE: None,
                                            Row.EPSILON_REL_IMAGE + Row.SE: None, Row.TIME_RATIO: None,
                                            Row.TIME_RATIO + Row.SE: None, Row.REFERENCE: False})]
    write_table(rows, SUMMARY_COLUMNS, tmp_path / "t", "A caption with 50% and_under.")
    back = read_table(tmp_path / "t.csv")
    assert back[0][Row.EPSILON_REL] == 0.5 and back[0][Row.VALID] is True and back[0][Row.NAME] == "s2-none"
    assert back[1][Row.EPSILON_REL] is None
    md = (tmp_path / "t.md").read_text()
    assert "| statue | s2-none |" in md and "50.0 % ± 1.0 %" in md
    assert md.splitlines()[-1].count(NOT_TIMED) == 3 and NOT_TIMED not in md.splitlines()[-2]
    tex = (tmp_path / "t.tex").read_text()
    assert r"50.0 \%" in tex and r"and\_under" in tex and "ε" not in tex


def test_a_missing_table_value_is_an_error(tmp_path):
    """Caught: a missing key printed as "–" (the old tables)."""
    row = _summary_row()
    del row[Row.V]
    with pytest.raises(ValueError, match="table column 'V': no value in the row of statue/s2-none"):
        write_table([row], SUMMARY_COLUMNS, tmp_path / "t")
    with pytest.raises(ValueError, match="table column 'V'"):
        write_table([_summary_row(**{Row.V: None})], SUMMARY_COLUMNS, tmp_path / "t")
    assert not (tmp_path / "t.csv").exists()
    assert all(c.absent is None and not c.se for c in VALIDATION_COLUMNS)


def test_table1_columns_come_from_the_entries():
    rows, columns = material_rows({"1": {"id": "1", "type": "lambert", "albedo": [0.1, 0.2, 0.3]},
                                   "5": {"id": "5", "type": "ggx", "roughness": 0.2}})
    assert [c.key for c in columns] == ["id", "type", "albedo", "roughness"]
    assert columns[2].fmt(rows[0]["albedo"]) == "(0.1, 0.2, 0.3)"
    assert columns[3].cell(rows[0]) == "" and isinstance(columns[0], Column)


def test_learners_figure_draws_the_ceiling_the_catalogue_names(tmp_path):
    """A learner at a larger M than the ceiling's: the ceiling line is still the named
    render's, and a table without it is an error. Caught: the ceiling taken as the row of
    the largest M (the old figure)."""
    from localbalance.figures.kinds import learners

    def row(name, learner, M, K, eps, objective="variance", reference=False):
        return _summary_row(**{Row.NAME: name, Row.LEARNER: learner, Row.M: M, Row.K: K, Row.OBJECTIVE: objective,
                               Row.REFERENCE: reference, Row.LEARNING: "none" if reference else "global",
                               Row.EPSILON_REL_WEIGHTS: eps, Row.STRATEGIES: 2,
                               Row.FILM: 16, Row.STRIDE: 8, Row.SEEDS: 3, Row.N: 64})   # the maps' film

    rows = [row("s2-none", "", 0, 0, 1.0, "", True), row("s2-global-M16-K2", "newton", 16, 2, 1.3),
            row("s2-global-M8-K1", "newton", 8, 1, 1.1), row("s2-global-M8-K2", "newton", 8, 2, 1.2),
            row("s2-global-M64-K1-grid", "grid", 64, 1, 1.25), row("s2-global-M64-K2-grid", "grid", 64, 2, 1.4),
            row("s2-global-M8-K1-grid", "grid", 8, 1, 1.0), row("s2-global-M8-K2-grid", "grid", 8, 2, 1.15),
            row("s2-global-M64-K1", "newton", 64, 1, 1.3), row("s2-global-M64-K2", "newton", 64, 2, 1.35)]
    rows = [r | {Row.SCENE: "box"} for r in rows]
    weights = make_render(tmp_path / "w", 1.0, 1.0, 64, learning="global", weights=(0.3, 0.7))
    renders = {("box", r[Row.NAME]): weights for r in rows}
    fig = learners.figure(rows, renders, {"box": "s2-global-M16-K2"})
    labels = [line.get_label() for line in fig.axes[0].lines]
    assert "ceiling: newton, M = 16, K = 2" in labels
    with pytest.raises(ValueError, match="no row of box's ceiling s2-global-M1024-K6"):
        learners.figure(rows, renders, {"box": "s2-global-M1024-K6"})


def test_plot_and_table_jobs_load_neither_mitsuba_nor_drjit():
    """Every package module the plot and table scripts import, imported in a fresh
    interpreter, loads neither Mitsuba nor Dr.Jit (a plot job stays cheap). Caught: an
    ``import mitsuba`` added to figures/tonemap.py."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    from localbalance.figures.kinds import FIGURE_KINDS
    from localbalance.pipeline import provenance

    scripts = Path(__file__).resolve().parents[2] / "workflow/scripts"
    modules = provenance.closure(scripts / "plot.py", scripts / "figure_table.py", scripts / "table_materials.py",
                                 *(f"figures.kinds.{k}" for k in FIGURE_KINDS))   # plot.py imports its kind by name
    names = ["localbalance" + ("" if m == "__init__" else f".{m}") for m in modules]
    code = ("import importlib, sys\n"
            f"for name in {names!r}: importlib.import_module(name)\n"
            "loaded = sorted(m for m in sys.modules if m.split('.')[0] in ('mitsuba', 'drjit'))\n"
            "assert not loaded, loaded\n")
    src = str(Path(__file__).resolve().parents[2] / "src")   # this checkout's package
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([src, os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "localbalance.figures.common" in names and "localbalance.measure.analysis" in names


def test_film_panel_plots_each_mode_against_its_film(tmp_path):
    """Fig. 14's film study: per mode, ε_rel per sample at each film's width, read from the
    rows the catalogue names. Caught: the panel's x taken from the lattice (the stride's
    output width, the same for every film) instead of the film."""
    from localbalance.figures.common import MODE_TITLES
    from localbalance.figures.kinds import decomposition
    from localbalance.vocabulary import LEARNED_MODES

    ref = make_render(tmp_path / "ref", 1.0, [[2.0] * 4] * 2 + [[1.0] * 4] * 2, 64)
    rows = [_summary_row(**{Row.SCENE: "statue", Row.NAME: "s2-none", Row.FILM: 16, Row.STRIDE: 4, Row.N: 64}),
            _summary_row(**{Row.SCENE: "statue", Row.NAME: "s2-global-M8-K2", Row.LEARNING: "global",
                            Row.REFERENCE: False, Row.FILM: 16, Row.STRIDE: 4, Row.N: 64, Row.K: 2})]
    films = []
    for F, eps in ((4, {"direct": 0.9, "global": 1.1}), (8, {"direct": 0.8, "global": 1.3})):
        rows.append(_summary_row(**{Row.SCENE: "statue", Row.NAME: f"s2-none-f{F}", Row.FILM: F, Row.STRIDE: F // 4}))
        for mode, e in eps.items():
            name = f"s2-{mode}-M8-K2-f{F}"
            films.append(name)
            rows.append(_summary_row(**{Row.SCENE: "statue", Row.NAME: name, Row.LEARNING: mode, Row.FILM: F,
                                        Row.STRIDE: F // 4, Row.REFERENCE: False, Row.K: 2,
                                        Row.EPSILON_REL_PER_SAMPLE: e}))
    fig = decomposition.figure(rows, {"statue": ref}, {"statue": films})
    panel = next(ax for ax in fig.axes if "lattice (M" in ax.get_xlabel())
    lines = {c.get_label(): c.lines[0] for c in panel.containers}
    assert set(lines) == {MODE_TITLES[m] for m in LEARNED_MODES}
    np.testing.assert_allclose(lines[MODE_TITLES["global"]].get_xdata(), [4, 8])
    np.testing.assert_allclose(lines[MODE_TITLES["global"]].get_ydata(), [110, 130])
    assert "a 4² lattice" in panel.get_xlabel()
