"""The cluster jobs and their SLURM limits (localbalance.pipeline.cluster): the jobs of a
budget from its plan, the estimate from a run's record and measured job sizes (made-up
numbers, so that each limit can be worked out by hand), and the rewriting of the profile
and of the doc's table, on copies in tmp_path."""

import json
import math
import shutil

import pytest
import yaml

from localbalance.files.scenes import parse_resolution
from localbalance.pipeline import cluster
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import read_config

CONFIG = read_config()
SECONDS = {"render": 3600.0, "render_batch": 7200.0, "groundtruth": 1800.0, "groundtruth_film": 900.0,
           "timing": 5400.0}


def record_of(budget: str, cores: int = 4) -> dict:
    """A run's record (docs/results/run.json's keys that the estimate reads) of ``budget``
    whose render rules took SECONDS."""
    return {"budget": budget, "commit": "0123abc",
            "by_rule": {r: {"jobs": 1, "seconds": s} for r, s in SECONDS.items()},
            "machine": {"cores": cores, "processor": "a test CPU"}, "software": {"variant": "llvm_ad_rgb"}}


def by_rule(jobs: list) -> dict[str, list]:
    out = {}
    for job in jobs:
        out.setdefault(job.rule, []).append(job)
    return out


def test_the_jobs_are_the_plans_with_their_samples():
    """cluster.jobs of the smoke budget: as many jobs of each rule as its plan has (the DAG's
    counts, tests/workflow/test_pipeline.py), each named once; each ground truth traces the
    budget's count on its lattice (the display one the display's count on the display's),
    worked out from the configuration.
    Caught: the display ground truths at the budget's groundtruth_spp (1 048 576 samples
    instead of 262 144: 1024 spp, not the display's 256)."""
    plan = build_plan({**CONFIG, "budget": "smoke"})
    jobs = by_rule(cluster.jobs(CONFIG, "smoke"))
    scenes = plan.settings.scenes
    assert {rule: len(js) for rule, js in jobs.items()} == {
        "render": len(plan.jobs) + len(plan.display_jobs),
        "render_batch": len(plan.batches) + len(plan.display_batches),
        "groundtruth": 2 * len(scenes) * 2, "groundtruth_film": len(plan.film_groundtruths),
        "timing": len(plan.timings)}
    for rule, js in jobs.items():
        assert len({j.name for j in js}) == len(js), rule
        assert all(j.samples > 0 and j.pixels > 0 for j in js), rule
    budget = CONFIG["budgets"]["smoke"]
    w, h = parse_resolution(budget["resolution"])
    lattice = (w // budget["stride"]) * (h // budget["stride"])
    shown = (w // budget["display"]["stride"]) * (h // budget["display"]["stride"])
    for job in jobs["groundtruth"]:
        if "/display/" in job.name:
            assert (job.samples, job.pixels) == (budget["display"]["groundtruth_spp"] * shown, shown), job
        else:
            assert (job.samples, job.pixels) == (budget["groundtruth_spp"] * lattice, lattice), job
    assert {j.name for j in jobs["groundtruth"]} == {f"{s}/{d}{i}" for s in scenes for d in ("", "display/")
                                                     for i in ("direct", "global")}


def test_the_estimate_of_the_records_budget_gives_back_its_seconds():
    """The estimate of the budget a record ran: each rule's hours are the record's seconds,
    its core-hours those times the record's cores, its runtime the largest job's minutes at
    the record's rate times SAFETY (rounded up, at least MIN_RUNTIME); another budget's
    hours scale with its samples. Without measured sizes, no mem_mb.
    Caught: the runtime in minutes without SAFETY (ceil(longest / 60))."""
    record = record_of("smoke", cores=4)
    est = cluster.estimate(CONFIG, "smoke", record, None)
    jobs = by_rule(cluster.jobs(CONFIG, "smoke"))
    assert set(est) == set(cluster.RULES)
    for rule, e in est.items():
        samples = sum(j.samples for j in jobs[rule])
        largest = max(jobs[rule], key=lambda j: j.samples)
        assert e["jobs"] == len(jobs[rule]) and e["samples"] == samples
        assert e["hours"] == pytest.approx(SECONDS[rule] / 3600)
        assert e["core_hours"] == pytest.approx(4 * SECONDS[rule] / 3600)
        assert (e["largest"], e["largest_samples"]) == (largest.name, largest.samples)
        minutes = largest.samples / samples * SECONDS[rule] / 60
        assert e["largest_hours"] == pytest.approx(minutes / 60)
        assert e["runtime"] == max(cluster.MIN_RUNTIME, math.ceil(minutes * cluster.SAFETY)), rule
        assert "mem_mb" not in e
    assert any(e["runtime"] > cluster.MIN_RUNTIME for e in est.values())   # the factor shows
    default = cluster.estimate(CONFIG, "default", record, None)
    for rule, e in default.items():
        assert e["hours"] == pytest.approx(est[rule]["hours"] * e["samples"] / est[rule]["samples"]), rule


def test_memory_and_time_of_the_measured_jobs():
    """Measured sizes (benchmarks/job_size.py's keys) of two lattices: a rule's memory is
    the line through its two runs, flat where the larger lattice took less, the timing
    stage's the renders'; mem_mb is that line at the rule's largest lattice times SAFETY (at
    least MIN_MEM_MB); a measured job that is the rule's largest and slower than the
    record's rate sets the runtime, in proportion to the pixels, where it was measured at
    the budget's counts.
    Caught: the slope not clamped at 0 (the ground truth's 400 MB at 1024 pixels against
    500 MB at 256 gave a falling line, 533 MB less 0.13 MB a pixel)."""
    record = record_of("smoke")
    jobs = by_rule(cluster.jobs(CONFIG, "smoke"))
    largest = max(jobs["render"], key=lambda j: j.samples)
    sizes = {"budget": "smoke", "rules": {
        "render": {"job": largest.name, "pixels_at_budget": 4096,
                   "runs": [{"pixels": 1024, "seconds": 7200.0, "max_rss_mb": 600.0},
                            {"pixels": 256, "seconds": 1800.0, "max_rss_mb": 300.0}]},
        "groundtruth": {"job": "not/the-largest", "pixels_at_budget": 4096,
                        "runs": [{"pixels": 256, "seconds": 1.0, "max_rss_mb": 500.0},
                                 {"pixels": 1024, "seconds": 2.0, "max_rss_mb": 400.0}]}}}
    model = cluster.memory_model(sizes)
    assert model["render"] == pytest.approx((200.0, 300.0 / 768))
    assert model["groundtruth"] == (500.0, 0.0)
    assert model["timing"] == model["render"]
    assert cluster.measured_hours(sizes["rules"]["render"]) == pytest.approx(7200.0 * 4 / 3600)
    est = cluster.estimate(CONFIG, "smoke", record, sizes)
    for rule in ("render", "groundtruth", "timing"):
        base, slope = model[rule]
        pixels = max(j.pixels for j in jobs[rule])
        assert est[rule]["mem_mb"] == max(cluster.MIN_MEM_MB, math.ceil((base + slope * pixels) * cluster.SAFETY)), rule
    assert "mem_mb" not in est["render_batch"]
    assert est["render"]["runtime"] == math.ceil(8 * 60 * cluster.SAFETY)   # the measured 8 hours
    assert est["groundtruth"]["runtime"] == cluster.estimate(CONFIG, "smoke", record, None)["groundtruth"]["runtime"]
    # sizes measured at another budget's counts: their memory line holds, their time not
    other, timed = cluster.estimate(CONFIG, "default", record, sizes), cluster.estimate(CONFIG, "default", record, None)
    assert {rule: e["runtime"] for rule, e in other.items()} == {rule: e["runtime"] for rule, e in timed.items()}
    assert "mem_mb" in other["render"]


def test_write_profile_changes_each_rules_limits_alone(tmp_path):
    """write_profile on a copy of profiles/slurm/config.yaml: every rule's runtime and
    mem_mb are the estimate's, and every other line (the default resources' runtime and
    mem_mb among them, the partitions, slurm_extra) is as it was; a profile without a rule's
    entry is refused by name.
    Caught: the runtime substituted in the whole profile instead of the rule's block (every
    rule got the last rule's runtime)."""
    path = tmp_path / "config.yaml"
    shutil.copy(cluster.PROFILE, path)
    before = path.read_text().splitlines()
    est = {rule: {"runtime": 11 + i, "mem_mb": 1001 + i} for i, rule in enumerate(cluster.RULES)}
    del est["render_batch"]["mem_mb"]   # a rule without measured memory keeps its own
    cluster.write_profile(path, est)
    profile = yaml.safe_load(path.read_text())
    old = yaml.safe_load("\n".join(before))
    for rule, e in est.items():
        resources = profile["set-resources"][rule]
        assert resources["runtime"] == e["runtime"], rule
        assert resources["mem_mb"] == e.get("mem_mb", old["set-resources"][rule]["mem_mb"]), rule
        assert {k: v for k, v in resources.items() if k not in ("runtime", "mem_mb")} == \
            {k: v for k, v in old["set-resources"][rule].items() if k not in ("runtime", "mem_mb")}, rule
    after = path.read_text().splitlines()
    assert len(after) == len(before)
    assert [a for a, b in zip(after, before) if a != b and not a.startswith(("    runtime: ", "    mem_mb: "))] == []
    assert profile["default-resources"] == old["default-resources"]
    path.write_text("\n".join(line for line in before if not line.startswith("  timing:")) + "\n")
    with pytest.raises(ValueError, match="no set-resources entry for timing"):
        cluster.write_profile(path, est)


def test_write_doc_replaces_the_text_between_the_markers(tmp_path):
    """write_doc: the text between MARKERS is the new one, the markers and the rest of the
    doc as they were; writing again replaces it again (the same doc for the same text).
    Caught: the end marker cut off with the old text (doc[end + len(MARKERS[1]):]: the
    doc had no end marker after the first write)."""
    path = tmp_path / "pipeline.md"
    head, tail = "# Pipeline\n\nbefore\n", "\nafter\n"
    path.write_text(f"{head}{cluster.MARKERS[0]}\nold table\n{cluster.MARKERS[1]}{tail}")
    cluster.write_doc(path, "| a | b |\n|---|---|")
    once = path.read_text()
    assert once == f"{head}{cluster.MARKERS[0]}\n| a | b |\n|---|---|\n{cluster.MARKERS[1]}{tail}"
    cluster.write_doc(path, "| a | b |\n|---|---|")
    assert path.read_text() == once
    cluster.write_doc(path, "new")
    assert path.read_text() == f"{head}{cluster.MARKERS[0]}\nnew\n{cluster.MARKERS[1]}{tail}"


def test_main_refuses_an_unknown_budget(capsys):
    """`python -m localbalance.pipeline.cluster --budget nope`: exit status 2 and one line
    that names the budgets allowed; nothing on stdout.
    Caught: the budget check left out (a KeyError of the plan instead)."""
    assert cluster.main(["--budget", "nope"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert "unknown budget 'nope'" in err and all(b in err for b in CONFIG["budgets"])


def test_the_site_profile_and_the_doc_are_the_scripts():
    """profiles/slurm/config.yaml's runtime and mem_mb of every render rule, and
    docs/pipeline.md's table of the paper budget, are what `python -m
    localbalance.pipeline.cluster --write` writes from the record and the measurements now.
    Caught: a runtime typed into the profile (render: 120)."""
    config = cluster.read_config()
    record = json.loads(cluster.RECORD.read_text())
    sizes = json.loads(cluster.SIZES.read_text()) if cluster.SIZES.exists() else None
    est = cluster.estimate(config, "paper", record, sizes)
    profile = yaml.safe_load(cluster.PROFILE.read_text())
    for rule, e in est.items():
        assert profile["set-resources"][rule]["runtime"] == e["runtime"], rule
        if "mem_mb" in e:
            assert profile["set-resources"][rule]["mem_mb"] == e["mem_mb"], rule
    assert cluster.doc_text("paper", est, record, sizes) in cluster.DOC.read_text()
