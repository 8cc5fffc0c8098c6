"""Where a run's files are (localbalance.pipeline.layout): what each table reads, as the
fields of a MeasuredRender, for the default budget's plan."""

import dataclasses

from localbalance.measure.analysis import MeasuredRender
from localbalance.pipeline import layout
from localbalance.pipeline.names import parse
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import read_config

PLAN = build_plan({**read_config(), "budget": "default"})
ROOT = "results/default"


def test_every_table_reads_a_measured_render_of_each_render_and_seed():
    """A figure's rows are its renders on each of their seeds, timed where its timing times
    them; the validation's every render of the plan, untimed. Caught: the validation's
    rows timed by Fig. 2's timing (fig None taken as a figure), and a timing file named
    for every row, timed or not."""
    fields = {f.name for f in dataclasses.fields(MeasuredRender)}
    for fig, figure in PLAN.figures.items():
        if not figure.renders:
            continue
        rows = layout.measured(PLAN, ROOT, fig)
        assert all(set(r) == fields for r in rows) and [MeasuredRender(**r) for r in rows]
        assert {(r["scene"], r["name"]) for r in rows} == set(figure.rows())
        jobs = set(layout.measured_jobs(PLAN, ROOT, fig))
        for r in rows:
            timed = PLAN.timing_of(r["scene"], r["name"], fig)
            assert (r["timing"] is None) == (timed is None), (fig, r["name"])
            assert r["reference"].endswith(parse(r["name"]).reference)
            assert r["groundtruth"] in jobs and (r["timing"] is None or r["timing"] in jobs)
    validation = layout.measured(PLAN, ROOT, None)
    assert {(r["scene"], r["seed"], r["name"]) for r in validation} == set(PLAN.renders)
    assert all(r["timing"] is None and r["timed_folder"] is None for r in validation)


def test_the_display_rows_are_measured_against_the_displays_reference_and_ground_truth():
    rows = layout.measured_display(PLAN, ROOT)
    assert {(r["scene"], r["name"]) for r in rows} == set(PLAN.display_renders)
    for r in rows:
        assert r["groundtruth"] == f"{ROOT}/groundtruth/{r['scene']}/display/global"
        assert r["render"].startswith(f"{ROOT}/display/") and r["reference"].startswith(f"{ROOT}/display/")
    assert set(layout.measured_display_jobs(PLAN, ROOT)) >= {r["groundtruth"] for r in rows}
