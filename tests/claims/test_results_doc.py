"""The record of a run and the results doc (localbalance.claims.results_doc): the jobs of
made-up records, the committed doc against its committed inputs, and the `results_doc`
rule on the smoke run (the session's `smoke` fixture, shared through conftest.py)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

from localbalance.claims import quantities, report, results_doc
from localbalance.files.tables import read_table, write_table
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import read_config

ROOT = Path(__file__).resolve().parents[2]
CONFIG = read_config()


def config_for(budget: str) -> dict:
    return {**CONFIG, "budget": budget}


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
    localbalance.claims.results_doc` (which also copies the summary into the README)."""
    folder = ROOT / results_doc.INPUTS
    if not (ROOT / results_doc.DOC).exists():
        pytest.skip("no default run is recorded in docs/results/ yet (snakemake results_doc --config budget=default)")
    doc, summary = results_doc.render(folder)
    assert (ROOT / results_doc.DOC).read_text() == doc
    assert (ROOT / results_doc.SUMMARY).read_text() == summary
    readme = (ROOT / results_doc.README).read_text()
    assert results_doc.readme_with_summary(readme, summary) == readme, "the README quotes another summary"
    assert (folder / results_doc.RUN).exists() and '"budget": "default"' in (folder / results_doc.RUN).read_text()


@pytest.mark.slow
def test_results_doc_rule_writes_the_doc_from_its_copied_inputs(smoke, tmp_path):
    """`snakemake results_doc` (smoke) copies the run's files into docs/results/ and writes
    docs/results.md from those copies alone; the record has every job of the run.
    Caught: the doc read from figures/ instead of the copies (differs once they differ)."""
    from snakemake_run import snakemake

    wd = tmp_path / "wf"
    shutil.copytree(smoke, wd, symlinks=True)
    # a checkout, as a run's record names its commit (results_doc.commit)
    subprocess.run(["git", "init", "-q", str(wd)], check=True)
    subprocess.run(["git", "-C", str(wd), "-c", "user.name=tests", "-c", "user.email=tests@localhost", "commit",
                    "-q", "--allow-empty", "-m", "the copied smoke run"], check=True)
    snakemake(wd, "results_doc", "--cores", "1", "--config", "budget=smoke")
    folder = wd / results_doc.INPUTS
    for name in ("claims.csv", f"{quantities.QUANTITIES_STEM}.csv", "fig06_renders_cornell_box.csv"):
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
    assert record["commit"] == subprocess.run(["git", "-C", str(wd), "rev-parse", "--short=12", "HEAD"],
                                              capture_output=True, text=True).stdout.strip()
    rows = read_table(folder / "claims.csv")
    rows[0]["verdict"] = "not reproduced" if rows[0]["verdict"] == "reproduced" else "reproduced"
    write_table(rows, report.CLAIM_COLUMNS, folder / "claims")
    assert results_doc.render(folder)[0] != doc


def test_a_run_outside_a_git_checkout_has_no_commit_to_publish(tmp_path):
    """A run record, and so the results doc, names its commit; a folder that is no git
    checkout is an error naming it, never a result of an unknown commit.
    Caught: commit() returning "unknown (not a git checkout)", as it did."""
    with pytest.raises(ValueError, match=f"{tmp_path} is not a git checkout"):
        results_doc.commit(tmp_path)
    assert results_doc.commit(ROOT).split()[0] == subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True).stdout.strip()
