"""The supplemental's claims (localbalance.pipeline.claims, data/claims.yaml), their own
quantities (measure/masks.py) and the results doc (pipeline/results_doc.py).

The verdicts are tested on made-up tables written and read as the pipeline writes and
reads them; the claims file against the supplemental's own numbers; the quantities on
made-up render folders with known answers; and the whole of it on the smoke run of
tests/workflow/test_pipeline.py (the session's `smoke` fixture, shared through conftest.py).
"""

from __future__ import annotations

import copy
import csv
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from localbalance.files import outputs
from localbalance.files.scenes import parse_resolution
from localbalance.measure import masks
from localbalance import supplemental
from localbalance.pipeline import claims, results_doc
from localbalance.pipeline import names
from localbalance.pipeline.plan import build_plan, read_config
from localbalance.files.tables import read_table, write_table
from localbalance.measure.columns import SUMMARY_COLUMNS, VALIDATION_COLUMNS
from localbalance.vocabulary import Row

ROOT = Path(__file__).resolve().parents[2]
CONFIG = read_config()
SPEC = claims.load()


def config_for(budget: str) -> dict:
    return {**CONFIG, "budget": budget}


# --- the verdict --------------------------------------------------------------------------

@pytest.mark.parametrize("kind, x, se, low, high, expected", [
    ("above", 1.4, 0.1, 1.0, 1.0, claims.REPRODUCED),         # 1.4 − 3·0.1 > 1
    ("above", 1.2, 0.1, 1.0, 1.0, claims.INCONCLUSIVE),       # the interval straddles 1
    ("above", 0.6, 0.1, 1.0, 1.0, claims.NOT_REPRODUCED),     # 0.6 + 3·0.1 ≤ 1
    ("above", 1.0, 0.0, 1.0, 1.0, claims.NOT_REPRODUCED),     # equal is not above
    ("below", 0.6, 0.1, 1.0, 1.0, claims.REPRODUCED),
    ("below", 1.4, 0.1, 1.0, 1.0, claims.NOT_REPRODUCED),
    ("band", 1.0, 0.05, 0.8, 1.25, claims.REPRODUCED),
    ("band", 1.2, 0.05, 0.8, 1.25, claims.INCONCLUSIVE),
    ("band", 2.0, 0.05, 0.8, 1.25, claims.NOT_REPRODUCED),
    ("above", 5.0, math.nan, 1.0, 1.0, claims.INCONCLUSIVE),  # a single seed: no standard error
    ("above", 5.0, None, 1.0, 1.0, claims.INCONCLUSIVE),
    ("band", math.nan, 0.1, 0.8, 1.25, claims.INCONCLUSIVE),  # no value (an empty mask)
    ("at_least", 0.1 - 1e-7, None, 0.1 - 1e-6, math.inf, claims.REPRODUCED),
    ("at_least", 0.09, None, 0.1 - 1e-6, math.inf, claims.NOT_REPRODUCED),
])
def test_verdict_at_three_standard_errors(kind, x, se, low, high, expected):
    """Caught: deciding on the value alone (x > low) instead of x − 3·se made the
    straddling rows 'reproduced'; `a >= low` in place of `a > low` made 'equal' above."""
    assert claims.verdict(kind, x, se, 3, low, high) == expected


# --- the claims file ------------------------------------------------------------------------

def test_the_claims_file_covers_the_supplemental():
    """Every claim the issue lists is in the file, once per configured scene where it says
    so; ε_rel claims come as a timed and a per-sample row. Caught: only the timed row of each
    ε_rel claim kept."""
    rows = claims.resolve(build_plan(config_for("default")), SPEC)
    text = [c.claim for c in rows]
    assert len(text) == len(set(text))
    groups = {c.group for c in rows}
    for group in ("Captions of Figs. 2–4", "The numbers of Figs. 6–10", "The α maps (Fig. 6, caption)",
                  "Global learning above the reference and above direct learning",
                  "The largest gain where indirect light dominates", "Three strategies on the bathroom",
                  "Convergence from every α₀ and the clamp", "The scenes"):
        assert group in groups, group
    eps = [c for c in rows if c.quantity.key in claims.VERSIONS or c.version]
    assert {c.version for c in eps} == {"timed", "per sample"}
    paper = [c for c in eps if c.group != claims.OWN_GROUP]
    assert sum(c.version == "timed" for c in paper) == sum(c.version == "per sample" for c in paper)
    # our efficiency objective claims the clock, not the samples (it trades V for rays)
    assert not any("efficiency objective" in c.claim and c.version == "per sample" for c in rows)
    for scene in CONFIG["scenes"]:
        for learning in ("direct", "global"):
            for K in (1, 8, 16):
                assert f"{scene}: ε_rel of {learning} learning, K = {K}, timed" in text
    captions = {c.claim for c in rows if c.group == "Captions of Figs. 2–4" and c.version == "timed"}
    assert {"cornell-box: global learning can achieve about 130 %, timed",
            "statue: global learning can achieve about 180 %, timed",
            "cornell-indirect: direct learning (Lu et al., Sbert et al.) achieves only about 90 %, timed"} <= captions


def test_the_supplementals_own_numbers_reproduce_its_claims():
    """Each claim for which the supplemental prints numbers, decided on those numbers (with
    no error), is reproduced: a rule whose direction contradicts the claim fails here.
    Caught: `below` for "global learning above direct learning" (16 rows), and the
    per-sample value taken as V / V_ref instead of V_ref / V."""
    decided = 0
    for claim in claims.resolve(build_plan(config_for("default")), SPEC):
        value = claims.supplemental_value(claim, SPEC["printed"])
        if value is None:
            continue
        kind, low, high, _ = claims.bounds(claim, value, SPEC["decision"])
        assert claims.verdict(kind, value, 0.0, 3, low, high) == claims.REPRODUCED, claim.claim
        decided += 1
    assert decided >= 80


def test_a_rule_with_a_wrong_direction_fails_its_test():
    """The check above, on a copy of the claims file whose ordering is turned round."""
    spec = copy.deepcopy(SPEC)
    entry = next(e for e in spec["claims"] if e["claim"].startswith("{scene}: global learning above direct"))
    entry["rule"] = "below"
    wrong = [c for c in claims.resolve(build_plan(config_for("default")), spec) if "above direct" in c.claim]
    for claim in wrong:
        value = claims.supplemental_value(claim, spec["printed"])
        kind, low, high, _ = claims.bounds(claim, value, spec["decision"])
        assert claims.verdict(kind, value, 0.0, 3, low, high) == claims.NOT_REPRODUCED


@pytest.mark.parametrize("change, message", [
    (lambda e: e.update(rule="bigger"), "rule 'bigger'; allowed: size, near"),
    (lambda e: e.update(colour="red"), "unknown keys ['colour']"),
    (lambda e: e.pop("than"), "rule above takes ['than']"),
    (lambda e: e["quantity"].update(table="fig06"), "table 'fig06'; allowed: curves"),
    (lambda e: e["quantity"]["render"].update(seed=1), "render keys ['seed']"),
])
def test_a_bad_claims_file_names_the_claim_and_what_is_allowed(tmp_path, change, message):
    """Caught: without the check of the rule's name, an unknown rule raised a KeyError that
    names neither the claim nor the rules allowed."""
    spec = copy.deepcopy(SPEC)
    entry = next(e for e in spec["claims"] if e["rule"] == "above" and isinstance(e["than"], dict))
    change(entry)
    path = tmp_path / "claims.yaml"
    path.write_text(yaml.safe_dump(spec, allow_unicode=True))
    with pytest.raises(claims.ClaimError, match=r"claim '\{scene\}: global learning above direct") as e:
        claims.load(path)
    assert message in str(e.value) and "\n" not in str(e.value)


# --- made-up tables ---------------------------------------------------------------------------

def fake_tables(config: dict, folder: Path) -> dict[str, Path]:
    """Every table the claims read, with made-up numbers (ε_rel 1 ± 0.01, α 0.5 ± 0.01 ...),
    written by the pipeline's own write_table, and the validation table's per-seed rows
    (ε_rel per sample 1 on every seed); {stem: CSV path}."""
    plan = build_plan(config)
    cat = plan.figures
    paths, per_seed = {}, {}
    ratios = ("epsilon_rel", "epsilon_rel_per_sample", claims.AT_STATED_N, "epsilon_rel_weights", "epsilon_rel_rays")
    for stem in claims.figure_tables(plan, claims.resolve(plan, SPEC)):
        fig = next(f for f in cat.values() if f.stem == stem)
        rows = []
        for scene, name in fig.rows():
            r = names.parse(name)
            seeds = plan.seeds(scene, name)
            rows.append({"scene": scene, "name": name, "strategies": r.strategies, "learning": r.learning,
                         "learn_spp": r.M or 0, "iterations": r.K or 0, "reference": r.learning == "none",
                         "film_resolution": r.film or parse_resolution(config["budgets"][config["budget"]]["resolution"])[0], "seeds": len(seeds),
                         **{k: 1.0 for k in (*ratios, "V", "time_ratio")},
                         **{f"{k}_se": 0.01 for k in (*ratios, "V", "time_ratio")}})
            for seed in seeds:
                per_seed[scene, name, seed] = {"scene": scene, "name": name, "seed": seed,
                                               "epsilon_rel_per_sample": 1.0, claims.AT_STATED_N: 1.0}
        write_table(rows, [c for c in SUMMARY_COLUMNS if c.key in rows[0]], folder / stem)
        paths[stem] = folder / f"{stem}.csv"
    write_table(list(per_seed.values()), [c for c in VALIDATION_COLUMNS if c.key in
                                          ("scene", "name", "seed", "epsilon_rel_per_sample", claims.AT_STATED_N)],
                folder / claims.VALIDATION_STEM)
    paths[claims.VALIDATION_STEM] = folder / f"{claims.VALIDATION_STEM}.csv"
    plan = claims.quantity_plan(build_plan(config), "R")
    rows = [{"scene": s, "name": "groundtruth", "direct_light_share": 0.5, "direct_light_share_se": 0.01,
             "direct_pixel_share": 0.5, "direct_pixel_share_se": 0.01, **{f"pixels_{m}": 10 for m in masks.MASKS}}
            for s in config["scenes"]]
    for entry in plan["renders"]:
        rows.append({**{k: entry[k] for k in (Row.SCENE, Row.NAME, *masks.RENDER_CONFIGURATION)},
                     "seeds": len(entry["folders"]), "weight_min": 0.1,
                     **{f"alpha_{m}": 0.5 for m in masks.MASKS}, **{f"alpha_{m}_se": 0.01 for m in masks.MASKS},
                     "clamp_distance_direct": 0.0, "clamp_distance_direct_se": 0.01,
                     "alpha0_spread": 0.0, "alpha0_spread_se": 0.01})
    write_table(rows, claims.QUANTITY_COLUMNS, folder / claims.QUANTITIES_STEM)
    paths[claims.QUANTITIES_STEM] = folder / f"{claims.QUANTITIES_STEM}.csv"
    return paths


def _set(path: Path, columns, match: dict, **values) -> None:
    """Change the values of the rows of a written table's CSV that match ``match``."""
    rows = read_table(path)
    hits = [r for r in rows if all(r[k] == v for k, v in match.items())]
    assert hits, match
    for r in hits:
        r.update(values)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows([{k: "" if v is None else v for k, v in r.items()} for r in rows])


def _verdicts(config, paths, folder) -> dict[str, dict]:
    rows = claims.write_claims(config, paths, folder / "claims")
    assert (folder / "claims.md").exists() and (folder / "claims.rst").exists()
    assert read_table(folder / "claims.csv")[0]["claim"] == rows[0]["claim"]
    return {r["claim"]: r for r in rows}


GLOBAL_ABOVE_DIRECT = "cornell-box: global learning above direct learning, K = 16, per sample"
SIZE = "cornell-box: ε_rel of global learning, K = 16, timed"


@pytest.mark.parametrize("globals_, directs, expected", [
    ((1.5, 0.01), (0.5, 0.01), claims.REPRODUCED),
    ((0.5, 0.01), (1.5, 0.01), claims.NOT_REPRODUCED),
    ((1.1, 0.1), (1.0, 0.1), claims.INCONCLUSIVE),
])
def test_made_up_tables_give_each_verdict_of_an_ordering(tmp_path, globals_, directs, expected):
    """Caught: the difference's standard error taken as the larger of the two, not their
    root sum of squares."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    stem = "fig06_renders_cornell_box"
    for learning, (x, se) in (("global", globals_), ("direct", directs)):
        _set(paths[stem], SUMMARY_COLUMNS, {"learning": learning, "iterations": 16, "learn_spp": 128},
             epsilon_rel_per_sample=x, epsilon_rel_per_sample_se=se)
    row = _verdicts(config, paths, tmp_path)[GLOBAL_ABOVE_DIRECT]
    assert row["verdict"] == expected
    assert row["reproduced"] == pytest.approx(globals_[0] - directs[0])
    assert row["se"] == pytest.approx(math.hypot(globals_[1], directs[1]))
    # ε_rel·T/T_ref of Fig. 6's global and direct K = 16 columns
    assert row["supplemental"] == pytest.approx(1.2734 * 298 / 296 - 0.4341 * 209 / 296)


@pytest.mark.parametrize("x, se, seeds, expected", [
    (1.27, 0.01, 3, claims.REPRODUCED),      # the supplemental's 127.34 %
    (3.0, 0.01, 3, claims.NOT_REPRODUCED),
    (1.27, 0.5, 3, claims.INCONCLUSIVE),
    (1.27, math.nan, 1, claims.INCONCLUSIVE),
])
def test_made_up_tables_give_each_verdict_of_a_size(tmp_path, x, se, seeds, expected):
    """Caught: a band that does not depend on the supplemental's value (3.0 reproduced)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    _set(paths["fig06_renders_cornell_box"], SUMMARY_COLUMNS,
         {"learning": "global", "iterations": 16, "learn_spp": 128}, epsilon_rel=x, epsilon_rel_se=se, seeds=seeds)
    row = _verdicts(config, paths, tmp_path)[SIZE]
    assert row["verdict"] == expected and row["supplemental"] == pytest.approx(1.2734)
    assert ("no standard error" in row["note"]) == (seeds == 1)
    assert "N = 8192 (supplemental: 32768)" in row["note"]


def test_a_budget_that_lacks_a_K_reads_the_nearest_below_and_says_so(tmp_path):
    """The smoke budget renders K = 1, 2: the supplemental's K = 8 and 16 read K = 2.
    Caught: the row of the smallest K read for every K."""
    config = config_for("smoke")
    paths = fake_tables(config, tmp_path)
    _set(paths["fig06_renders_cornell_box"], SUMMARY_COLUMNS, {"learning": "global", "iterations": 2},
         epsilon_rel=1.7)
    rows = _verdicts(config, paths, tmp_path)
    for K in (8, 16):
        row = rows[f"cornell-box: ε_rel of global learning, K = {K}, timed"]
        assert row["reproduced"] == 1.7 and f"K = 2 (supplemental: {K})" in row["note"]
    assert rows["cornell-box: ε_rel of global learning, K = 1, timed"]["reproduced"] == 1.0


def test_a_best_is_chosen_on_the_first_seed_and_reported_on_the_others(tmp_path):
    """The captions' "can achieve": the render of the supplemental's method with the largest
    ε_rel on the first seed, reported as the mean of the other seeds (one degree of freedom
    for two), so that the noise that made it the best on seed 1 does not count. A render of
    another learner never wins. Caught: the value of the seed that chose it reported (1.9
    for 1.3), and a best over every learner (the grid's 9.0)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    stem = "fig02_efficiency_cornell_box"
    v = paths[claims.VALIDATION_STEM]
    for seed, value in ((1, 1.9), (2, 1.3), (3, 1.2)):
        _set(v, None, {"scene": "cornell-box", "name": "s2-global-M128-K8", "seed": seed},
             epsilon_rel_per_sample=value)
    _set(paths[stem], SUMMARY_COLUMNS, {"name": "s2-global-M128-K8"}, time_ratio=1.0, time_ratio_se=0.0)
    grid = next(n for s_, n in build_plan(config).figures["fig15"].rows()
                if s_ == "cornell-box" and "-grid-" in n)
    _set(v, None, {"scene": "cornell-box", "name": grid}, epsilon_rel_per_sample=9.0)
    rows = _verdicts(config, paths, tmp_path)
    row = rows["cornell-box: global learning can achieve about 130 %, per sample"]
    assert row["reproduced"] == pytest.approx(1.25) and row["se"] == pytest.approx(0.05) and row["df"] == 1
    assert "best: cornell-box M = 128, K = 8, chosen on seed 1, reported on 2 other seeds" in row["note"]
    assert rows["cornell-box: global learning can achieve about 130 %, timed"]["reproduced"] == pytest.approx(1.25)


def test_a_missing_quantity_is_an_error_naming_the_claim(tmp_path):
    """Caught: a missing column read as NaN (an 'inconclusive' that hides a renamed key)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    rows = read_table(paths[claims.QUANTITIES_STEM])
    columns = [c for c in claims.QUANTITY_COLUMNS if c.key != "alpha_unlit"]
    write_table(rows, columns, paths[claims.QUANTITIES_STEM].with_suffix(""))
    with pytest.raises(claims.ClaimError, match="no column 'alpha_unlit'"):
        claims.write_claims(config, paths, tmp_path / "claims")


# --- the quantities on made-up render folders ----------------------------------------------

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
    m = masks.masks(outputs.RenderFolder(_folder(tmp_path / "d", D)), outputs.RenderFolder(_folder(tmp_path / "g", G)), ids)
    assert m["lit"].tolist() == [[True, True, True, False, False]]
    assert m["unlit"].tolist() == [[True, False, False, False, False]]
    assert m["indirect"].tolist() == [[False, True, False, False, False]]
    assert m["direct"].tolist() == [[False, False, True, False, False]]
    share, se = masks.direct_share(outputs.RenderFolder(tmp_path / "d"), outputs.RenderFolder(tmp_path / "g"), m["lit"])
    assert share == pytest.approx(1.1 / 2.0, rel=1e-6) and 0 < se < 0.01
    assert masks.pixel_share(m["direct"], m["lit"]) == pytest.approx((1 / 3, math.sqrt(2 / 27)))


def test_alpha_statistics_and_spread_over_alpha0(tmp_path):
    """α is the BRDF weight: a mask of pixels at BRDF weight 0.8 has mean 0.8; the spread
    over α₀ is the range of the final α. Caught: the light weight read as α (0.2)."""
    H, W = 2, 3
    a = np.array([[0.8, 0.8, 0.1], [0.9, 0.5, 0.5]])
    weights = np.stack([1 - a, a], axis=-1)
    render = outputs.RenderFolder(_folder(tmp_path / "r", np.ones((H, W)), weights))
    m = {"unlit": np.array([[True, True, False], [False, False, False]]),
         "indirect": np.zeros((H, W), bool), "direct": np.array([[False, False, True], [True, False, False]])}
    stats = masks.alpha_statistics([render], m)
    assert stats["alpha_unlit"] == pytest.approx(0.8) and stats["alpha_unlit_se"] == pytest.approx(0.0, abs=1e-7)
    assert math.isnan(stats["alpha_indirect"])
    assert stats["clamp_distance_direct"] == pytest.approx(0.0, abs=1e-7)   # 0.1 and 0.9: at the clamp
    other = outputs.RenderFolder(_folder(tmp_path / "o", np.ones((H, W)), np.stack([1 - a + 0.1, a - 0.1], axis=-1)))
    spread, _ = masks.alpha0_spread({0.1: [other], 0.5: [render]}, np.ones((H, W), bool))
    assert spread == pytest.approx(0.1)
    assert masks.weight_min([render, other]) == pytest.approx(0.0, abs=1e-6)   # α − 0.1 reaches 0
    assert masks.weight_min([render]) == pytest.approx(0.1)


# --- the record of a run and the results doc -------------------------------------------------

class _Record:
    """What Snakemake's persistence records of an output (the fields the record reads)."""

    def __init__(self, rule, job_hash, start, end):
        self.rule, self.job_hash, self.starttime, self.endtime = rule, job_hash, start, end


def test_the_jobs_of_a_run_and_the_time_they_were_busy(tmp_path):
    """The outputs of one job (its rule and hash) count once, from its start to its last
    output; the union of overlapping intervals is the busy time. Caught: a job taken as
    (rule, start, end), which counted a table's three files, each with its own end, thrice."""
    for name in ("a.csv", "a.md", "b", "c"):
        (tmp_path / name).write_text("x")
    records = {"a.csv": _Record("t", 1, 0.0, 10.0), "a.md": _Record("t", 1, 0.0, 10.5),
               "b": _Record("r", 2, 5.0, 20.0), "c": _Record("r", 3, 30.0, 40.0)}
    found = results_doc.jobs(lambda p: records.get(Path(p).name), [str(tmp_path)])
    assert [(j["rule"], j["start"], j["end"]) for j in found] == [("t", 0.0, 10.5), ("r", 5.0, 20.0),
                                                                 ("r", 30.0, 40.0)]
    assert results_doc.busy_seconds(found) == 30.0


def test_the_committed_results_doc_is_what_its_inputs_give():
    """docs/results.md and docs/summary.md are exactly what results_doc writes from the
    committed docs/results/ (a default run's claims, quantities, tables and record), and
    the README quotes that summary. After a new run: `snakemake results_doc --config
    budget=default`; then, and after a change of the doc's code, `python -m
    localbalance.pipeline.results_doc` (which also copies the summary into the README)."""
    folder = ROOT / results_doc.INPUTS
    if not (ROOT / results_doc.DOC).exists():
        pytest.skip("no default run is recorded in docs/results/ yet (snakemake results_doc --config budget=default)")
    doc, summary = results_doc.render(folder)
    assert (ROOT / results_doc.DOC).read_text() == doc
    assert (ROOT / results_doc.SUMMARY).read_text() == summary
    readme = (ROOT / results_doc.README).read_text()
    assert results_doc.readme_with_summary(readme, summary) == readme, "the README quotes another summary"
    assert (folder / results_doc.RUN).exists() and '"budget": "default"' in (folder / results_doc.RUN).read_text()


# --- the smoke run ------------------------------------------------------------------------------

@pytest.mark.slow
def test_every_claims_quantity_is_in_the_smoke_tables(smoke):
    """The smoke run wrote a row for every claim, each read from its tables. Caught: a key
    of claims.yaml misspelt (alpha_unlt) stops the claims rule, and with it the run."""
    config = config_for("smoke")
    folder = smoke / "figures/smoke"
    rows = read_table(folder / "claims.csv")
    plan = build_plan(config)
    resolved = claims.resolve(plan, SPEC)
    assert [r["claim"] for r in rows] == [c.claim for c in resolved]
    assert {r["verdict"] for r in rows} <= set(claims.VERDICTS)
    tables = {p.stem: read_table(p) for p in folder.glob("*.csv")}
    cat = plan.figures
    for claim in resolved:
        for q in (claim.quantity, claim.than):
            if isinstance(q, claims.Quantity):
                claims.read(q, tables, config, cat, claim.claim)   # raises on a missing row or key
    quantities = read_table(folder / f"{claims.QUANTITIES_STEM}.csv")
    assert all(0.1 - 1e-6 <= r["weight_min"] <= 0.5 for r in quantities if r["name"] != "groundtruth")
    for key in ("direct_light_share", "direct_pixel_share"):
        shares = {r["scene"]: r[key] for r in quantities if r["name"] == "groundtruth"}
        assert set(shares) == set(CONFIG["scenes"]) and all(0 < s <= 1 for s in shares.values())


@pytest.mark.slow
def test_the_report_opens_on_the_claims(smoke):
    """The report's front page is the claims table, each row linking to its figure.
    Caught: the front page's include of the table lost (the report opened on the text alone)."""
    from snakemake_run import snakemake

    snakemake(smoke, "--report", "claims-report.html", "--config", "budget=smoke")
    html = (smoke / "claims-report.html").read_text()
    first = read_table(smoke / "figures/smoke/claims.csv")[0]
    assert "decided on this run" in html and first["claim"].split(":")[0] in html
    assert "fig02_efficiency_cornell_box.png" in html and "showResultInfo" in html
    assert "list-table" not in html   # the table was rendered, not shown as text


@pytest.mark.slow
def test_results_doc_rule_writes_the_doc_from_its_copied_inputs(smoke, tmp_path):
    """`snakemake results_doc` (smoke) copies the run's files into docs/results/ and writes
    docs/results.md from those copies alone; the record has every job of the run.
    Caught: the doc read from figures/ instead of the copies (differs once they differ)."""
    from snakemake_run import snakemake

    wd = tmp_path / "wf"
    shutil.copytree(smoke, wd, symlinks=True)
    snakemake(wd, "results_doc", "--cores", "1", "--config", "budget=smoke")
    folder = wd / results_doc.INPUTS
    for name in ("claims.csv", f"{claims.QUANTITIES_STEM}.csv", "fig06_renders_cornell_box.csv"):
        assert (folder / name).read_bytes() == (wd / "figures/smoke" / name).read_bytes()
    doc, summary = results_doc.render(folder)
    assert (wd / results_doc.DOC).read_text() == doc and (wd / results_doc.SUMMARY).read_text() == summary
    record = yaml.safe_load((folder / results_doc.RUN).read_text())
    config = config_for("smoke")
    plan = build_plan(config)
    assert record["by_rule"]["render"]["jobs"] == len(plan.jobs) + len(plan.display_jobs)
    assert record["by_rule"]["render_batch"]["jobs"] == len(plan.batches) + len(plan.display_batches)
    assert record["by_rule"]["groundtruth"]["jobs"] == 2 * len(CONFIG["scenes"]) * (1 + (plan.display is not None))
    measured = [f for f in plan.figures.values() if f.renders]
    assert record["by_rule"]["figure_table"]["jobs"] == len(measured)   # each writes 3 files
    assert record["by_rule"]["claim_table"]["jobs"] == 1
    assert 0 < record["busy_s"] <= record["span_s"]
    assert record["validation"]["agree"] == record["validation"]["renders"] > 40
    for text in ("## The run", "wall time", "commit", "## What reproduces", "## Every claim"):
        assert text in doc
    rows = read_table(folder / "claims.csv")
    rows[0]["verdict"] = "not reproduced" if rows[0]["verdict"] == "reproduced" else "reproduced"
    write_table(rows, claims.CLAIM_COLUMNS, folder / "claims")
    assert results_doc.render(folder)[0] != doc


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
    assert jobs["figure_table"] == len(claims.figure_tables(smoke_plan, claims.resolve(smoke_plan)))
    assert not any(rule.startswith("plot_") for rule in jobs)


def test_a_render_the_timing_stage_did_not_time_is_inconclusive_and_says_so(tmp_path):
    """A timed ε_rel that reads "not timed" (the tables' word for it) decides nothing.
    Caught: float("not timed") stopped the claims rule."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    _set(paths["fig06_renders_cornell_box"], SUMMARY_COLUMNS,
         {"learning": "global", "iterations": 16, "learn_spp": 128}, epsilon_rel="not timed")
    row = _verdicts(config, paths, tmp_path)[SIZE]
    assert row["verdict"] == claims.INCONCLUSIVE and "no value: not timed" in row["note"]
    assert "not timed" not in _verdicts(config, paths, tmp_path)[SIZE.replace("timed", "per sample")]["note"]


# --- what the supplemental states ---------------------------------------------------------------

ATTRIBUTION = re.compile(r"(\w+) = [^;()]+ \(supplemental: ([^)]+)\)")


@pytest.mark.parametrize("budget", ["smoke", "default"])
def test_every_attribution_in_the_notes_is_a_stated_fact(tmp_path, budget):
    """Every "(supplemental: v)" of a note names a fact of data/supplemental.yaml's
    `stated` list with that value. Caught: max_depth noted as "(supplemental: 8)", a value
    the supplemental never states (the paper budget's own choice)."""
    config = config_for(budget)
    rows = _verdicts(config, fake_tables(config, tmp_path), tmp_path)
    stated = supplemental.facts()["stated"]
    found = 0
    for row in rows.values():
        for name, value in ATTRIBUTION.findall(row["note"]):
            facts = [f["value"] for key, f in stated.items() if key == name or key.startswith(f"{name}_")]
            assert any(str(v) == value or (isinstance(v, list) and int(value) in v) for v in facts), \
                (row["claim"], name, value)
            found += 1
    assert found > 50


def test_the_stated_facts_quote_the_supplemental():
    """Each stated fact's quote is in the supplemental's text (where this checkout has it
    beside it, as the project's machines do), line breaks and hyphenation aside."""
    text = ROOT.parent / "shared" / "paper" / "supplemental.txt"
    if not text.exists():
        pytest.skip("the supplemental's text is not beside this checkout")
    flat = " ".join(re.sub(r"-\n", "", text.read_text(encoding="utf-8")).split())
    for name, fact in supplemental.facts()["stated"].items():
        assert " ".join(fact["quote"].split()) in flat, name


def test_the_printed_numbers_that_disagree_are_flagged():
    """Fig. 9, direct learning, K = 1 prints V = 8.87 and T = 866 s, which give ε_rel 49 %,
    against its printed 89.45 %; Fig. 9's global K = 8 is 0.48 % off, just beyond the 0.43 %
    its digits allow. No other column of Figs. 6–10 is beyond the rounding of its digits.
    Caught: a tolerance of V's rounding alone (0.005/V, T's left out) flagged statue's
    direct K = 1 and global K = 8 too."""
    printed = SPEC["printed"]
    flagged = [(kind, scene, learning, K) for kind, block in printed.items() for scene, fig in block.items()
               for learning, columns in fig.items() if learning != "reference"
               for K, entry in columns.items() if claims.printed_disagreement(entry, fig["reference"])]
    assert flagged == [("renders", "bathroom", "direct", 1), ("renders", "bathroom", "global", 8)]
    assert claims.printed_disagreement(printed["renders"]["bathroom"]["direct"][1],
                                       printed["renders"]["bathroom"]["reference"]) == pytest.approx(0.4915, abs=1e-3)


def test_undecided_rows_and_rereadings_stay_out_of_the_tally(tmp_path):
    """An empty mask is not applicable, an absolute V of a rebuilt scene not comparable, the
    clamp true by construction; "global above the reference" re-reads the size row of the
    same ε_rel. None of them is counted. Caught: the tally counting every row with a
    decided verdict (re-readings twice), and an empty mask's NaN left 'inconclusive'."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    q = paths[claims.QUANTITIES_STEM]
    _set(q, None, {"scene": "statue", "name": "groundtruth"}, pixels_unlit=0)
    _set(q, None, {"scene": "statue", "name": "s2-global-M128-K16"}, alpha_unlit="")
    _set(paths["fig06_renders_cornell_box"], None, {"learning": "global", "iterations": 16, "learn_spp": 128},
         epsilon_rel_per_sample=1.27, epsilon_rel_per_sample_se=0.001)
    rows = _verdicts(config, paths, tmp_path)
    unlit = rows["statue, global learning: where no light arrives directly, BRDF sampling wins (α above 0.5)"]
    assert unlit["verdict"] == claims.NOT_APPLICABLE and "empty mask" in unlit["note"]
    assert rows["statue: V of the reference (α = 0.5), which scales with the rebuilt scene's brightness"][
        "verdict"] == claims.NOT_COMPARABLE
    assert rows["no learned weight below 0.1 (every scene, render, seed and iteration)"]["verdict"] == \
        claims.BY_CONSTRUCTION
    size = rows["cornell-box: ε_rel of global learning, K = 16, per sample"]
    above = rows["cornell-box: global learning above the reference, K = 16, per sample"]
    assert above["same_as"] == size["id"] and size["same_as"] is None
    assert above["verdict"] == size["verdict"] == claims.REPRODUCED
    counted = [r for r in rows.values() if r["verdict"] in claims.DECIDED and r["same_as"] is None]
    assert sum(claims.tally(list(rows.values())).values()) == len(counted) < len(rows) - 10


def test_a_departure_measured_in_the_run_or_a_study_is_the_cause(tmp_path):
    """Bathroom, global K = 16, per sample: 3.0 in the run (not reproduced against the
    supplemental's 1.75), 1.75 at N = 32768 from its phases → cause "N"; with the value at
    N as bad, a study at M = 512, N = 32768 that reproduces it → the study's change; neither
    → "unexplained", naming both. Caught: the cause read from the row's own verdict
    (every row "unexplained"), and a study's table read at the run's M (no row at M = 128)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path / "run")
    study = fake_tables(config, tmp_path / "study")
    stem, match = "fig09_renders_bathroom", {"learning": "global", "iterations": 16, "learn_spp": 128}
    claim = "bathroom: ε_rel of global learning, K = 16, per sample"
    _set(paths[stem], None, match, epsilon_rel_per_sample=3.0, epsilon_rel_per_sample_se=0.01,
         **{claims.AT_STATED_N: 1.75, f"{claims.AT_STATED_N}_se": 0.01})
    rows = {r["claim"]: r for r in claims.write_claims(config, paths, tmp_path / "c")}
    assert rows[claim]["verdict"] == claims.NOT_REPRODUCED and rows[claim]["cause"].startswith("N: ")
    _set(paths[stem], None, match, **{claims.AT_STATED_N: 3.0})
    for table in (stem, "fig10_bathroom_three_strategies"):   # the study's shown M is 512
        rows_study = read_table(study[table])
        for r in rows_study:
            if r["learn_spp"] == 128:
                r["learn_spp"], r["name"] = 512, r["name"].replace("-M128", "-M512")
        write_table(rows_study, [c for c in SUMMARY_COLUMNS if c.key in rows_study[0]], tmp_path / "study" / table)
    _set(study[stem], None, {**match, "learn_spp": 512}, epsilon_rel_per_sample=1.75)
    studies = {"bathroom_counts": {stem: study[stem], "fig10_bathroom_three_strategies":
                                   study["fig10_bathroom_three_strategies"]},
               "indirect_light": {claims.QUANTITIES_STEM: study[claims.QUANTITIES_STEM]}}
    rows = {r["claim"]: r for r in claims.write_claims(config, paths, tmp_path / "c", None, studies)}
    assert rows[claim]["cause"].startswith("at the supplemental's M = 512 and N = 32768 it is reproduced (the "
                                           "committed study bathroom_counts")
    assert "committed study bathroom_counts" in rows[claim]["note"]
    _set(study[stem], None, {**match, "learn_spp": 512}, epsilon_rel_per_sample=3.0)
    rows = {r["claim"]: r for r in claims.write_claims(config, paths, tmp_path / "c", None, studies)}
    assert rows[claim]["cause"] == (f"{claims.UNEXPLAINED}; not reproduced at N = 32768; not reproduced "
                                    f"at the supplemental's M = 512 and N = 32768")
