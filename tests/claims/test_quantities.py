"""What the claims read (localbalance.claims.quantities): the tables of the claims and of
what they need, and the claims' own quantities on made-up render folders with known
answers and on the smoke run (the session's `smoke` fixture, shared through conftest.py)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from localbalance.claims import quantities, reading, spec
from localbalance.files import outputs
from localbalance.files.tables import read_table
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import read_config

CONFIG = read_config()
SPEC = spec.load()


def config_for(budget: str) -> dict:
    return {**CONFIG, "budget": budget}


def _folder(path: Path, image: np.ndarray, weights: np.ndarray | None = None, spp: int = 64) -> Path:
    """A render folder: luminance ``image`` (grey RGB), unit variances, optional weights."""
    H, W = image.shape
    S = 0 if weights is None else weights.shape[-1]
    result = outputs.Result(
        image=np.repeat(image[..., None], 3, axis=-1).astype(np.float32),
        variance=np.full((H, W), 1e-4), variance_image=np.full((H, W), 1e-4),
        weights=np.zeros((H, W, 0)) if weights is None else weights,
        history=np.zeros((0, H, W, 0)) if weights is None else np.stack([np.full_like(weights, 0.5), weights]),
        strategies=("light", "brdf")[:S], stats={"spp": spp, "spp_image": spp})
    outputs.write([result], [str(path)])
    return path


def test_masks_sort_pixels_by_how_light_reaches_them(tmp_path):
    """One pixel each: unlit (D = 0), indirect (D ≤ G/2), direct (D > G/2), background (id
    −1) and black (G = 0). Caught: D < G/2 as 'direct' (the comparison turned round)."""
    D = np.array([[0.0, 0.2, 0.9, 0.9, 0.0]])
    G = np.array([[0.5, 0.5, 1.0, 1.0, 0.0]])
    ids = np.array([[0, 0, 0, -1, 0]])
    m = quantities.masks(outputs.RenderFolder(_folder(tmp_path / "d", D)), outputs.RenderFolder(_folder(tmp_path / "g", G)), ids)
    assert m["lit"].tolist() == [[True, True, True, False, False]]
    assert m["unlit"].tolist() == [[True, False, False, False, False]]
    assert m["indirect"].tolist() == [[False, True, False, False, False]]
    assert m["direct"].tolist() == [[False, False, True, False, False]]
    share, se = quantities.direct_share(outputs.RenderFolder(tmp_path / "d"), outputs.RenderFolder(tmp_path / "g"), m["lit"])
    assert share == pytest.approx(1.1 / 2.0, rel=1e-6) and 0 < se < 0.01
    assert quantities.pixel_share(m["direct"], m["lit"]) == pytest.approx((1 / 3, math.sqrt(2 / 27)))


def test_alpha_statistics_and_spread_over_alpha0(tmp_path):
    """α is the BRDF weight: a mask of pixels at BRDF weight 0.8 has mean 0.8; the spread
    over α₀ is the range of the final α. Caught: the light weight read as α (0.2)."""
    H, W = 2, 3
    a = np.array([[0.8, 0.8, 0.1], [0.9, 0.5, 0.5]])
    weights = np.stack([1 - a, a], axis=-1)
    render = outputs.RenderFolder(_folder(tmp_path / "r", np.ones((H, W)), weights))
    m = {"unlit": np.array([[True, True, False], [False, False, False]]),
         "indirect": np.zeros((H, W), bool), "direct": np.array([[False, False, True], [True, False, False]])}
    stats = quantities.alpha_statistics([render], m)
    assert stats["alpha_unlit"] == pytest.approx(0.8) and stats["alpha_unlit_se"] == pytest.approx(0.0, abs=1e-7)
    assert math.isnan(stats["alpha_indirect"])
    assert stats["clamp_distance_direct"] == pytest.approx(0.0, abs=1e-7)   # 0.1 and 0.9: at the clamp
    other = outputs.RenderFolder(_folder(tmp_path / "o", np.ones((H, W)), np.stack([1 - a + 0.1, a - 0.1], axis=-1)))
    spread, _ = quantities.alpha0_spread({0.1: [other], 0.5: [render]}, np.ones((H, W), bool))
    assert spread == pytest.approx(0.1)
    assert quantities.weight_min([render, other]) == pytest.approx(0.0, abs=1e-6)   # α − 0.1 reaches 0
    assert quantities.weight_min([render]) == pytest.approx(0.1)


# --- the smoke run ------------------------------------------------------------------------------

@pytest.mark.slow
def test_every_claims_quantity_is_in_the_smoke_tables(smoke):
    """The smoke run wrote a row for every claim, each read from its tables. Caught: a key
    of claims.yaml misspelt (alpha_unlt) stops the claims rule, and with it the run."""
    config = config_for("smoke")
    folder = smoke / "figures/smoke"
    rows = read_table(folder / "claims.csv")
    plan = build_plan(config)
    resolved = spec.resolve(plan, SPEC)
    assert [r["claim"] for r in rows] == [c.claim for c in resolved]
    assert {r["verdict"] for r in rows} <= set(spec.VERDICTS)
    tables = {p.stem: read_table(p) for p in folder.glob("*.csv")}
    for claim in resolved:
        for q in (claim.quantity, claim.than):
            if isinstance(q, spec.Quantity):
                reading.read(q, tables, plan, claim.claim)   # raises on a missing row or key
    measured = read_table(folder / f"{quantities.QUANTITIES_STEM}.csv")
    assert all(0.1 - 1e-6 <= r["weight_min"] <= 0.5 for r in measured if r["name"] != "groundtruth")
    for key in ("direct_light_share", "direct_pixel_share"):
        shares = {r["scene"]: r[key] for r in measured if r["name"] == "groundtruth"}
        assert set(shares) == set(CONFIG["scenes"]) and all(0 < s <= 1 for s in shares.values())


@pytest.mark.slow
def test_the_claims_target_builds_the_claims_and_what_they_need(tmp_path):
    """`snakemake claims` plans the claims, the tables and renders they read, and no
    drawing. Caught: the claims target left out of the Snakefile (no rule `claims`)."""
    from snakemake_run import copy_workflow, planned, snakemake

    wd = copy_workflow(tmp_path / "wf")
    jobs = planned(snakemake(wd, "-n", "claims", "--config", "budget=smoke"))
    assert {"claim_quantities", "claim_table", "figure_table", "groundtruth", "material_ids"} <= set(jobs)
    assert jobs["claim_table"] == jobs["claim_quantities"] == 1
    smoke_plan = build_plan(config_for("smoke"))
    assert jobs["figure_table"] == len(quantities.figure_tables(smoke_plan, spec.resolve(smoke_plan)))
    assert not any(rule.startswith("plot_") for rule in jobs)
