"""The claims decided (localbalance.claims.decide, written by claims.report.write_claims):
the verdict, the claims file against the supplemental's own numbers, and the rows of
made-up tables written and read as the pipeline writes and reads them."""

from __future__ import annotations

import copy
import csv
import math
import re
from pathlib import Path

import pytest

from localbalance import supplemental
from localbalance.claims import decide, printed, quantities, report, spec
from localbalance.files.scenes import parse_resolution
from localbalance.files.tables import read_table, write_table
from localbalance.measure.columns import SUMMARY_COLUMNS, VALIDATION_COLUMNS
from localbalance.pipeline import names
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import read_config
from localbalance.vocabulary import Row

ROOT = Path(__file__).resolve().parents[2]
CONFIG = read_config()
SPEC = spec.load()


def config_for(budget: str) -> dict:
    return {**CONFIG, "budget": budget}


# --- the verdict --------------------------------------------------------------------------

@pytest.mark.parametrize("kind, x, se, low, high, expected", [
    ("above", 1.4, 0.1, 1.0, 1.0, spec.REPRODUCED),         # 1.4 − 3·0.1 > 1
    ("above", 1.2, 0.1, 1.0, 1.0, spec.INCONCLUSIVE),       # the interval straddles 1
    ("above", 0.6, 0.1, 1.0, 1.0, spec.NOT_REPRODUCED),     # 0.6 + 3·0.1 ≤ 1
    ("above", 1.0, 0.0, 1.0, 1.0, spec.NOT_REPRODUCED),     # equal is not above
    ("below", 0.6, 0.1, 1.0, 1.0, spec.REPRODUCED),
    ("below", 1.4, 0.1, 1.0, 1.0, spec.NOT_REPRODUCED),
    ("band", 1.0, 0.05, 0.8, 1.25, spec.REPRODUCED),
    ("band", 1.2, 0.05, 0.8, 1.25, spec.INCONCLUSIVE),
    ("band", 2.0, 0.05, 0.8, 1.25, spec.NOT_REPRODUCED),
    ("above", 5.0, math.nan, 1.0, 1.0, spec.INCONCLUSIVE),  # a single seed: no standard error
    ("above", 5.0, None, 1.0, 1.0, spec.INCONCLUSIVE),
    ("band", math.nan, 0.1, 0.8, 1.25, spec.INCONCLUSIVE),  # no value (an empty mask)
    ("at_least", 0.1 - 1e-7, None, 0.1 - 1e-6, math.inf, spec.REPRODUCED),
    ("at_least", 0.09, None, 0.1 - 1e-6, math.inf, spec.NOT_REPRODUCED),
])
def test_verdict_at_three_standard_errors(kind, x, se, low, high, expected):
    """Caught: deciding on the value alone (x > low) instead of x − 3·se made the
    straddling rows 'reproduced'; `a >= low` in place of `a > low` made 'equal' above."""
    assert decide.verdict(kind, x, se, 3, low, high) == expected


# --- the claims file against the supplemental's numbers -------------------------------------

def test_the_supplementals_own_numbers_reproduce_its_claims():
    """Each claim for which the supplemental prints numbers, decided on those numbers (with
    no error), is reproduced: a rule whose direction contradicts the claim fails here.
    Caught: `below` for "global learning above direct learning" (16 rows), and the
    per-sample value taken as V / V_ref instead of V_ref / V."""
    decided = 0
    for claim in spec.resolve(build_plan(config_for("default")), SPEC):
        value = printed.supplemental_value(claim, SPEC.printed)
        if value is None:
            continue
        kind, low, high, _ = decide.bounds(claim, value, SPEC.decision)
        assert decide.verdict(kind, value, 0.0, 3, low, high) == spec.REPRODUCED, claim.claim
        decided += 1
    assert decided >= 80


def test_a_rule_with_a_wrong_direction_fails_its_test():
    """The check above, on a copy of the claims file whose ordering is turned round."""
    raw = copy.deepcopy(spec.read())
    entry = next(e for e in raw["claims"] if e["claim"].startswith("{scene}: global learning above direct"))
    entry["rule"] = "below"
    turned = spec.ClaimsSpec.of(raw)
    wrong = [c for c in spec.resolve(build_plan(config_for("default")), turned) if "above direct" in c.claim]
    for claim in wrong:
        value = printed.supplemental_value(claim, turned.printed)
        kind, low, high, _ = decide.bounds(claim, value, turned.decision)
        assert decide.verdict(kind, value, 0.0, 3, low, high) == spec.NOT_REPRODUCED


# --- made-up tables ---------------------------------------------------------------------------

def fake_tables(config: dict, folder: Path) -> dict[str, Path]:
    """Every table the claims read, with made-up numbers (ε_rel 1 ± 0.01 of 40 degrees of
    freedom, α 0.5 ± 0.01 ...),
    written by the pipeline's own write_table, and the validation table's per-seed rows
    (ε_rel per sample 1 on every seed); {stem: CSV path}."""
    plan = build_plan(config)
    cat = plan.figures
    paths, per_seed = {}, {}
    ratios = ("epsilon_rel", "epsilon_rel_per_sample", spec.AT_STATED_N, "epsilon_rel_weights", "epsilon_rel_rays")
    held_out = [k + Row.HELD_OUT for k in ("epsilon_rel_per_sample", spec.AT_STATED_N, "epsilon_rel_rays")]
    for stem in quantities.figure_tables(plan, spec.resolve(plan, SPEC)):
        fig = next(f for f in cat.values() if f.stem == stem)
        rows = []
        for scene, name in fig.rows():
            r = names.parse(name)
            seeds = plan.seeds(scene, name)
            rows.append({"scene": scene, "name": name, "strategies": r.strategies, "learning": r.learning,
                         "learn_spp": r.M or 0, "iterations": r.K or 0, "reference": r.learning == "none",
                         "film_resolution": r.film or parse_resolution(config["budgets"][config["budget"]]["resolution"])[0], "seeds": len(seeds),
                         **{k: 1.0 for k in (*ratios, *held_out, "V", "time_ratio")},
                         **{f"{k}_se": 0.01 for k in (*ratios, *held_out, "V", "time_ratio")},
                         **{f"{k}_df": 40.0 for k in (*ratios, *held_out, "V", "time_ratio")}})
            for seed in seeds:
                per_seed[scene, name, seed] = {"scene": scene, "name": name, "seed": seed,
                                               "epsilon_rel_per_sample": 1.0, spec.AT_STATED_N: 1.0,
                                               "epsilon_rel_rays": 1.0}
        write_table(rows, [c for c in SUMMARY_COLUMNS if c.key in rows[0]], folder / stem)
        paths[stem] = folder / f"{stem}.csv"
    write_table(list(per_seed.values()), [c for c in VALIDATION_COLUMNS if c.key in
                                          ("scene", "name", "seed", "epsilon_rel_per_sample", spec.AT_STATED_N,
                                           "epsilon_rel_rays")],
                folder / quantities.VALIDATION_STEM)
    paths[quantities.VALIDATION_STEM] = folder / f"{quantities.VALIDATION_STEM}.csv"
    plan = quantities.quantity_plan(build_plan(config), "R")
    rows = [{"scene": s, "name": "groundtruth", "direct_light_share": 0.5, "direct_light_share_se": 0.01,
             "direct_pixel_share": 0.5, "direct_pixel_share_se": 0.01, **{f"pixels_{m}": 10 for m in quantities.MASKS}}
            for s in config["scenes"]]
    for render in plan.renders:
        rows.append({**render.configuration.row(), "seeds": len(render.folders), "weight_min": 0.1,
                     **{f"alpha_{m}": 0.5 for m in quantities.MASKS}, **{f"alpha_{m}_se": 0.01 for m in quantities.MASKS},
                     "clamp_distance_direct": 0.0, "clamp_distance_direct_se": 0.01,
                     "alpha0_spread": 0.0, "alpha0_spread_se": 0.01})
    write_table(rows, report.QUANTITY_COLUMNS, folder / quantities.QUANTITIES_STEM)
    paths[quantities.QUANTITIES_STEM] = folder / f"{quantities.QUANTITIES_STEM}.csv"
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
    rows = report.write_claims(build_plan(config), paths, folder / "claims")
    assert (folder / "claims.md").exists() and (folder / "claims.rst").exists()
    assert read_table(folder / "claims.csv")[0]["claim"] == rows[0]["claim"]
    return {r["claim"]: r for r in rows}


GLOBAL_ABOVE_DIRECT = "cornell-box: global learning above direct learning, K = 16, per sample"
SIZE = "cornell-box: ε_rel of global learning, K = 16, timed"


@pytest.mark.parametrize("globals_, directs, expected", [
    ((1.5, 0.01), (0.5, 0.01), spec.REPRODUCED),
    ((0.5, 0.01), (1.5, 0.01), spec.NOT_REPRODUCED),
    ((1.1, 0.1), (1.0, 0.1), spec.INCONCLUSIVE),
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
    (1.27, 0.01, 3, spec.REPRODUCED),      # the supplemental's 127.34 %
    (3.0, 0.01, 3, spec.NOT_REPRODUCED),
    (1.27, 0.5, 3, spec.INCONCLUSIVE),
    (1.27, math.nan, 1, spec.INCONCLUSIVE),
])
def test_made_up_tables_give_each_verdict_of_a_size(tmp_path, x, se, seeds, expected):
    """A value not reproduced says on which side of the band it lies; an inconclusive one
    with an error, the bound it lies within q·SE of. Caught: a band that does not depend
    on the supplemental's value (3.0 reproduced), the direction of a size read as that of
    an ordering ("below" for 3.0)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    _set(paths["fig06_renders_cornell_box"], SUMMARY_COLUMNS,
         {"learning": "global", "iterations": 16, "learn_spp": 128}, epsilon_rel=x, epsilon_rel_se=se, seeds=seeds,
         epsilon_rel_df=2 if seeds > 1 else "")
    row = _verdicts(config, paths, tmp_path)[SIZE]
    assert row["verdict"] == expected and row["supplemental"] == pytest.approx(1.2734)
    assert ("no standard error" in row["note"]) == (seeds == 1)
    assert "N = 8192 (supplemental: 32768)" in row["note"]
    assert row["direction"] == ("above" if expected == spec.NOT_REPRODUCED else "")
    if expected == spec.INCONCLUSIVE and seeds > 1:
        q = decide.quantile(0.01, 2)
        assert f"within q·SE = {100 * q * se:.1f} % (q = {q:.2f}) of the bound" in row["note"]


def test_where_the_printed_numbers_disagree_the_row_is_decided_against_both(tmp_path):
    """Fig. 9's bathroom, direct learning, K = 1: its printed ε_rel 89.45 % (per sample 89.2 %)
    and its printed V and T (V_ref/V 49.0 %) disagree. Per sample 0.89 ± 0.01 is reproduced
    against the one and not against the other: "readings differ", outside the tally, with
    both values in the note; 3.0 ± 0.01 is not reproduced against both, and keeps that
    verdict. Caught: the row decided against the printed ε_rel alone (reproduced, and
    counted)."""
    config = config_for("default")
    claim = "bathroom: ε_rel of direct learning, K = 1, per sample"
    for x, expected in ((0.89, spec.READINGS_DIFFER), (3.0, spec.NOT_REPRODUCED)):
        paths = fake_tables(config, tmp_path / str(x))
        _set(paths["fig09_renders_bathroom"], None, {"learning": "direct", "iterations": 1, "learn_spp": 128},
             epsilon_rel_per_sample=x, epsilon_rel_per_sample_se=0.01)
        rows = _verdicts(config, paths, tmp_path / str(x))
        row = rows[claim]
        assert row["verdict"] == expected, row["note"]
        assert "against the printed V and T (49.0 %)" in row["note"] and "printed ε_rel (89.2 %)" in row["note"]
        counted = [r for r in rows.values() if r["verdict"] in spec.DECIDED and r["same_as"] is None]
        assert (row in counted) == (expected != spec.READINGS_DIFFER)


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
    ε_rel on the first seed, reported as the summary's mean of the other seeds, with its
    error and degrees of freedom (1.25 ± 0.05, 30), so that the noise that made it the best
    on seed 1 does not count; timed over a ratio of 1.0 ± 0.02 of 4 degrees of freedom,
    Welch–Satterthwaite's; by rays, its own held-out mean, against the caption's number.
    A render of another learner never wins. Caught: the value of the seed that chose it
    reported (1.9 for 1.3), a best over every learner (the grid's 9.0), and the held-out
    degrees of freedom taken as the seeds less one (1)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    stem = "fig02_efficiency_cornell_box"
    held = "epsilon_rel_per_sample" + Row.HELD_OUT
    v = paths[quantities.VALIDATION_STEM]
    for seed, value in ((1, 1.9), (2, 1.3), (3, 1.2)):
        _set(v, None, {"scene": "cornell-box", "name": "s2-global-M128-K8", "seed": seed},
             epsilon_rel_per_sample=value)
    _set(paths[stem], SUMMARY_COLUMNS, {"name": "s2-global-M128-K8"}, time_ratio=1.0, time_ratio_se=0.02,
         time_ratio_df=4, **{held: 1.25, held + "_se": 0.05, held + "_df": 30})
    grid = next(n for s_, n in build_plan(config).figures["fig15"].rows()
                if s_ == "cornell-box" and "-grid-" in n)
    _set(v, None, {"scene": "cornell-box", "name": grid}, epsilon_rel_per_sample=9.0)
    _set(v, None, {"scene": "cornell-box", "name": "s2-global-M128-K8", "seed": 1}, epsilon_rel_rays=1.9)
    rays = "epsilon_rel_rays" + Row.HELD_OUT
    _set(paths[stem], SUMMARY_COLUMNS, {"name": "s2-global-M128-K8"}, **{rays: 1.1, rays + "_se": 0.02, rays + "_df": 20})
    rows = _verdicts(config, paths, tmp_path)
    assert "cornell-box: global learning can achieve about 130 %, per sample" not in rows   # a caption's: timed
    timed = rows["cornell-box: global learning can achieve about 130 %, timed"]
    errors = (0.04, 0.02)
    assert timed["reproduced"] == pytest.approx(1.25) and timed["se"] == pytest.approx(1.25 * math.hypot(*errors))
    assert timed["df"] == pytest.approx((0.04 ** 2 + 0.02 ** 2) ** 2 / (0.04 ** 4 / 30 + 0.02 ** 4 / 4))
    assert "best: cornell-box M = 128, K = 8, chosen on seed 1, reported on 2 other seeds" in timed["note"]
    by_rays = rows["cornell-box: global learning can achieve about 130 %, by rays"]
    assert (by_rays["reproduced"], by_rays["se"], by_rays["df"]) == pytest.approx((1.1, 0.02, 20))
    assert by_rays["supplemental"] == timed["supplemental"] == pytest.approx(1.3)


def test_a_ceiling_is_read_by_the_claims_that_name_it_alone(tmp_path):
    """The learners' and the control variate's tables hold the converged ceilings (Newton at a
    larger M) beside the renders compared: "Newton at the largest M" reads the learners' M,
    and a ceiling with a learner reads that learner's ceiling. Made-up ε_rel (weights alone):
    1 everywhere, the ceilings 5 (Newton) and 7 (the control variate), Newton at M = 128,
    K = 16 2, and the control variate there 3. Caught: the ceiling's M = 1024 taken as the
    largest M (the reaches row read 1/5, not 1/2)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    plan = build_plan(config)
    top = plan.figures["fig15"].ceiling["cornell-box"]
    top_cv = names.with_learner(top, "newton-cv")
    def at_largest_M(fig, learner):
        return next(n for s_, n in plan.figures[fig].rows() if s_ == "cornell-box"
                    and (names.parse(n).learner, names.parse(n).M, names.parse(n).K) == (learner, 128, 16))

    for fig, stem in (("fig15", "fig15_learners"), ("fig16", "fig16_control_variate")):
        _set(paths[stem], SUMMARY_COLUMNS, {"scene": "cornell-box", "name": top}, epsilon_rel_weights=5.0)
        _set(paths[stem], SUMMARY_COLUMNS, {"scene": "cornell-box", "name": at_largest_M(fig, "newton")},
             epsilon_rel_weights=2.0)
    cv = paths["fig16_control_variate"]
    _set(cv, SUMMARY_COLUMNS, {"scene": "cornell-box", "name": top_cv}, epsilon_rel_weights=7.0)
    _set(cv, SUMMARY_COLUMNS, {"scene": "cornell-box", "name": at_largest_M("fig16", "newton-cv")},
         epsilon_rel_weights=3.0)
    rows = _verdicts(config, paths, tmp_path)
    reaches = rows["cornell-box: grid-reuse at the smallest M reaches Newton at the largest M, K = 16 (weights alone)"]
    assert reaches["reproduced"] == pytest.approx(0.5)
    at_M = rows["cornell-box: the control variate beats the best α (the converged ceiling) at the largest M, "
                "K = 16 (final render alone)"]
    assert at_M["reproduced"] == pytest.approx(3.0 - 5.0) and at_M["verdict"] == spec.NOT_REPRODUCED
    converged = rows["cornell-box: the control variate beats the best α at convergence (both at the ceiling's "
                     "M and K, final render alone)"]
    assert converged["reproduced"] == pytest.approx(7.0 - 5.0) and converged["verdict"] == spec.REPRODUCED


def test_a_missing_quantity_is_an_error_naming_the_claim(tmp_path):
    """Caught: a missing column read as NaN (an 'inconclusive' that hides a renamed key)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    rows = read_table(paths[quantities.QUANTITIES_STEM])
    columns = [c for c in report.QUANTITY_COLUMNS if c.key != "alpha_unlit"]
    write_table(rows, columns, paths[quantities.QUANTITIES_STEM].with_suffix(""))
    with pytest.raises(spec.ClaimError, match="no column 'alpha_unlit'"):
        report.write_claims(build_plan(config), paths, tmp_path / "claims")


def test_a_render_the_timing_stage_did_not_time_is_inconclusive_and_says_so(tmp_path):
    """A timed ε_rel that reads "not timed" (the tables' word for it) decides nothing.
    Caught: float("not timed") stopped the claims rule."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    _set(paths["fig06_renders_cornell_box"], SUMMARY_COLUMNS,
         {"learning": "global", "iterations": 16, "learn_spp": 128}, epsilon_rel="not timed")
    row = _verdicts(config, paths, tmp_path)[SIZE]
    assert row["verdict"] == spec.INCONCLUSIVE and "no value: not timed" in row["note"]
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
    numbers = SPEC.printed
    flagged = [(kind, scene, learning, K) for kind, block in numbers.items() for scene, fig in block.items()
               for learning, columns in fig.items() if learning != "reference"
               for K, entry in columns.items() if printed.printed_disagreement(entry, fig["reference"])]
    assert flagged == [("renders", "bathroom", "direct", 1), ("renders", "bathroom", "global", 8)]
    assert printed.printed_disagreement(numbers["renders"]["bathroom"]["direct"][1],
                                       numbers["renders"]["bathroom"]["reference"]) == pytest.approx(0.4915, abs=1e-3)


def test_undecided_rows_and_rereadings_stay_out_of_the_tally(tmp_path):
    """An empty mask is not applicable, an absolute V of a rebuilt scene not comparable, the
    clamp true by construction: none of them is counted. "Global above the reference" is
    an ordering on the same ε_rel as a size row: two claims, both counted. Caught: the
    tally counting every row with a decided verdict, an empty mask's NaN left
    'inconclusive', and the ordering taken as a re-reading of the size (its rule left out
    of what a row claims)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path)
    q = paths[quantities.QUANTITIES_STEM]
    _set(q, None, {"scene": "statue", "name": "groundtruth"}, pixels_unlit=0)
    _set(q, None, {"scene": "statue", "name": "s2-global-M128-K16"}, alpha_unlit="")
    _set(paths["fig06_renders_cornell_box"], None, {"learning": "global", "iterations": 16, "learn_spp": 128},
         epsilon_rel_per_sample=1.27, epsilon_rel_per_sample_se=0.001)
    rows = _verdicts(config, paths, tmp_path)
    unlit = rows["statue, global learning: where no light arrives directly, BRDF sampling wins (α above 0.5)"]
    assert unlit["verdict"] == spec.NOT_APPLICABLE and "empty mask" in unlit["note"]
    assert rows["statue: V of the reference (α = 0.5), which scales with the rebuilt scene's brightness"][
        "verdict"] == spec.NOT_COMPARABLE
    assert rows["no learned weight below 0.1 (every scene, render, seed and iteration)"]["verdict"] == \
        spec.BY_CONSTRUCTION
    size = rows["cornell-box: ε_rel of global learning, K = 16, per sample"]
    above = rows["cornell-box: global learning above the reference, K = 16, per sample"]
    assert above["same_as"] is None and size["same_as"] is None
    assert above["verdict"] == size["verdict"] == spec.REPRODUCED
    counted = [r for r in rows.values() if r["verdict"] in spec.DECIDED and r["same_as"] is None]
    assert sum(decide.tally(list(rows.values())).values()) == len(counted) < len(rows) - 10


def _bathroom_at_M512(tables: dict[str, Path]) -> None:
    """Made-up bathroom tables at M = 512, the bathroom study's shown M (in place)."""
    for table in ("fig09_renders_bathroom", "fig10_bathroom_three_strategies"):
        rows = read_table(tables[table])
        for r in rows:
            if r["learn_spp"] == 128:
                r["learn_spp"], r["name"] = 512, r["name"].replace("-M128", "-M512")
        write_table(rows, [c for c in SUMMARY_COLUMNS if c.key in rows[0]], tables[table].with_suffix(""))


def _study_paths(config: dict, tables: dict[str, Path]) -> dict[str, dict[str, Path]]:
    """{study: {stem: made-up table}}: the stems each study of claims.yaml has for the
    configuration (quantities.study_tables), from one set of made-up tables."""
    plan = build_plan(config)
    return {name: {stem: tables[stem] for stem in stems}
            for name, stems in quantities.study_tables(SPEC, plan, spec.resolve(plan, SPEC)).items()}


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
         **{spec.AT_STATED_N: 1.75, f"{spec.AT_STATED_N}_se": 0.01})
    rows = {r["claim"]: r for r in report.write_claims(build_plan(config), paths, tmp_path / "c")}
    assert rows[claim]["verdict"] == spec.NOT_REPRODUCED and rows[claim]["cause"].startswith("N: ")
    _set(paths[stem], None, match, **{spec.AT_STATED_N: 3.0})
    _bathroom_at_M512(study)
    _set(study[stem], None, {**match, "learn_spp": 512}, epsilon_rel_per_sample=1.75)
    studies = _study_paths(config, study)
    rows = {r["claim"]: r for r in report.write_claims(build_plan(config), paths, tmp_path / "c", None, studies)}
    assert rows[claim]["cause"].startswith("at the supplemental's M = 512 and N = 32768 it is reproduced (the "
                                           "committed study bathroom_counts")
    assert "committed study bathroom_counts" in rows[claim]["note"]
    _set(study[stem], None, {**match, "learn_spp": 512}, epsilon_rel_per_sample=3.0)
    rows = {r["claim"]: r for r in report.write_claims(build_plan(config), paths, tmp_path / "c", None, studies)}
    assert rows[claim]["cause"] == (f"{decide.UNEXPLAINED}; not reproduced at N = 32768; not reproduced "
                                    f"at the supplemental's M = 512 and N = 32768")


def test_the_indirect_light_study_decides_the_indirect_boxs_epsilon_rows(tmp_path):
    """The indirect box's per-sample and by-rays ε rows, its scene rows and its α maps are
    also decided on the study's tables (Figs. 4 and 8, the quantities; not the timed rows, nor a row of
    another scene), a caption's best chosen on the study's own per-seed rows; a row the
    run does not reproduce and the study does names the study as its cause. Caught: the
    study's tables without its validation table (a best read the run's seeds), and the
    study read for Fig. 8's rows alone (its tables list without curves)."""
    config = config_for("default")
    paths = fake_tables(config, tmp_path / "run")
    study = fake_tables(config, tmp_path / "study")
    _bathroom_at_M512(study)
    studies = _study_paths(config, study)
    assert set(studies["indirect_light"]) == {quantities.QUANTITIES_STEM, quantities.VALIDATION_STEM,
                                              "fig04_efficiency_cornell_indirect", "fig08_renders_cornell_indirect"}
    direct = "cornell-indirect: ε_rel of direct learning, K = 1, per sample"   # the supplemental's 54.3 %
    match = {"learning": "direct", "iterations": 1, "learn_spp": 128}
    _set(paths["fig08_renders_cornell_indirect"], None, match, epsilon_rel_per_sample=1.18)
    _set(study["fig08_renders_cornell_indirect"], None, match, epsilon_rel_per_sample=0.55)
    best = "cornell-indirect: global learning can achieve about 200 %, by rays"   # a caption: timed and by rays
    held = Row.EPSILON_REL_RAYS + Row.HELD_OUT
    _set(paths["fig04_efficiency_cornell_indirect"], None, {"learning": "global"}, **{held: 1.2})
    _set(study["fig04_efficiency_cornell_indirect"], None, {"learning": "global"}, **{held: 2.0})
    rows = {r["claim"]: r for r in report.write_claims(build_plan(config), paths, tmp_path / "c", None, studies)}
    what = SPEC.studies["indirect_light"].what
    assert rows[direct]["verdict"] == spec.NOT_REPRODUCED
    assert rows[direct]["cause"] == f"{what} it is reproduced (the committed study indirect_light; see the note)"
    assert f"{what} (the committed study indirect_light, 3 seeds): 55.0 ± 1.0 % (reproduced)" in rows[direct]["note"]
    assert rows[best]["verdict"] == spec.NOT_REPRODUCED and "indirect_light" in rows[best]["cause"]
    assert "200.0 ± 1.0 % (reproduced)" in rows[best]["note"]
    cited = {c for c, r in rows.items() if "committed study indirect_light" in r["note"]}
    assert all(c.startswith("cornell-indirect") and not c.endswith(", timed") for c in cited)
    assert {"cornell-indirect: indirect illumination dominates (light share)", direct, best,
            "cornell-indirect, global learning: where light arrives mainly indirectly, BRDF sampling wins "
            "(α above 0.5)"} <= cited


@pytest.mark.parametrize("df, q", [(1, 31.821), (2, 6.965), (10, 2.764), (math.inf, 2.326)])
def test_the_bound_is_students_t_at_1_percent(df, q):
    """The one-sided 99 % quantiles of a t table (and the normal's for infinite df); no
    bound below one degree of freedom."""
    assert decide.quantile(0.01, df) == pytest.approx(q, abs=5e-4)
    assert math.isnan(decide.quantile(0.01, 0.5))
