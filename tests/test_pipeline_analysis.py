"""The measurements of the pipeline (method.md §3) on synthetic render folders."""

import json
import math

import numpy as np
import pytest

from localbalance.measure.analysis import (Render, efficiency_map, mean_weights, measure
                                   relative_efficiency, z_score, z_threshold)
from localbalance.files.outputs import Result, write
from localbalance.vocabulary import Stat
from localbalance.measure.metrics import luminance_weights
from localbalance.pipeline.tables import MEASURE_COLUMNS, material_rows, read_table, write_table


def make_render(path, luminance, variance, spp, time_s, learning="none"):
    """A render folder written by outputs.write: a grey image of this luminance, both
    variances equal (so N·Var(pixel mean) = variance), stats of one seed."""
    lum = np.broadcast_to(np.asarray(luminance, dtype=np.float32), (4, 4))
    var = np.broadcast_to(np.asarray(variance, dtype=np.float64), (4, 4))
    V = float(var.mean())
    stats = {Stat.V: V, Stat.V_IMAGE: V, Stat.T: time_s, Stat.N: spp, Stat.N_IMAGE: spp,
             Stat.EFFICIENCY: 1 / (V * time_s), Stat.EFFICIENCY_PER_SAMPLE: 1 / (V * spp),
             Stat.EFFICIENCY_IMAGE: 1 / (V * time_s), Stat.EFFICIENCY_IMAGE_PER_SAMPLE: 1 / (V * spp),
             Stat.LEARNING: learning, Stat.M: 0, Stat.K: 0, Stat.STRATEGIES: ["light", "brdf"],
             Stat.ALPHA0: 0.5, Stat.SEED: 1}
    rgb = np.repeat(lum[..., None], 3, axis=-1) / luminance_weights().sum()
    write([Result(rgb, var, var, np.zeros((4, 4, 0)), np.zeros((0, 4, 4, 0)), (), stats)], [str(path)])
    return Render(path)


def test_z_score_uses_both_standard_errors(tmp_path):
    gt = make_render(tmp_path / "gt", 1.0, 16.0, 1024, 1.0)
    r = make_render(tmp_path / "r", 1.1, 64.0, 256, 1.0)
    se_r = math.sqrt(16 * 64.0 / 256) / 16  # sqrt(sum s^2 / N) / pixels
    se_gt = math.sqrt(16 * 16.0 / 1024) / 16
    assert z_score(r, gt) == pytest.approx(0.1 / math.hypot(se_r, se_gt), rel=1e-5)


def test_threshold_of_the_false_alarm_rate():
    assert z_threshold(6.3e-5) == pytest.approx(4.0, abs=0.01)
    assert z_threshold(0.05) == pytest.approx(1.96, abs=0.01)


def test_relative_and_per_pixel_efficiency(tmp_path):
    ref = make_render(tmp_path / "ref", 1.0, [[2.0] * 4] * 3 + [[0.0] * 4], 64, 2.0)
    r = make_render(tmp_path / "r", 1.0, 1.0, 64, 3.0)
    V_ref = 2.0 * 12 / 16
    assert relative_efficiency(r, ref) == pytest.approx(V_ref * 2.0 / (1.0 * 3.0))
    assert relative_efficiency(r, ref, "epsilon_rel_per_sample") == pytest.approx(V_ref / 1.0)
    eff = efficiency_map(r, ref)
    np.testing.assert_allclose(eff[:3], 2.0 * 2.0 / (1.0 * 3.0))
    assert np.isnan(eff[3]).all()  # no signal in the reference: no efficiency


def test_measure_row_flags_a_biased_render(tmp_path):
    gt = make_render(tmp_path / "gt", 1.0, 1.0, 4096, 1.0)
    ref = make_render(tmp_path / "ref", 1.0, 1.0, 64, 1.0)
    biased = make_render(tmp_path / "b", 1.5, 1.0, 64, 1.0, learning="global")
    assert measure(ref, ref, gt, 6.3e-5)["valid"]
    row = measure(biased, ref, gt, 6.3e-5)
    assert not row["valid"] and row["z"] > 4 and row["epsilon_rel"] == pytest.approx(1.0)


def test_mean_weights_over_a_mask():
    history = np.zeros((3, 2, 2, 2))
    history[..., 1] = np.arange(3)[:, None, None]
    history[:, 0, 0, 1] = 9  # outside the mask
    mask = np.array([[False, True], [True, True]])
    np.testing.assert_allclose(mean_weights(history, mask)[:, 1], [0, 1, 2])


def test_tables_round_trip_in_three_formats(tmp_path):
    rows = [{"scene": "statue", "name": "s2-none", "epsilon_rel": 1.0, "V": 0.5, "T": 2.0,
             "valid": True, "z": -0.5, "alpha0": 0.5, "learning": "none"}]
    write_table(rows, MEASURE_COLUMNS, tmp_path / "t", "A caption with 50% and_under.")
    back = read_table(tmp_path / "t.csv")
    assert back[0]["epsilon_rel"] == 1.0 and back[0]["valid"] is True and back[0]["name"] == "s2-none"
    assert "| statue | s2-none |" in (tmp_path / "t.md").read_text()
    tex = (tmp_path / "t.tex").read_text()
    assert r"100.0 \%" in tex and r"and\_under" in tex and "ε" not in tex


def test_table1_columns_come_from_the_entries():
    rows, columns = material_rows({"1": {"id": "1", "type": "lambert", "albedo": [0.1, 0.2, 0.3]},
                                   "5": {"id": "5", "type": "ggx", "roughness": 0.2}})
    assert [c.key for c in columns] == ["id", "type", "albedo", "roughness"]
    assert columns[2].fmt(rows[0]["albedo"]) == "(0.1, 0.2, 0.3)"
