"""The claims table's report (localbalance.claims.report), on the smoke run (the
session's `smoke` fixture, shared through conftest.py); the tables it writes are read
back by tests/claims/test_decide.py."""

from __future__ import annotations

import pytest

from localbalance.files.tables import read_table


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


def test_a_row_with_nothing_to_say_folds_nothing_and_shows_no_empty_direction():
    """An inconclusive row has no direction and no cause (both ""): its verdict cell is
    the verdict alone and its folded cells leave the cause out; a not-reproduced row
    shows its direction. Caught: "inconclusive ()" and an empty "cause:" on the page."""
    from localbalance.claims.report import glance_and_folded

    row = {"id": 1, "claim": "c", "verdict": "inconclusive", "direction": "", "cause": "", "note": "n",
           "source": "Fig. 6", "rule": "r", "same_as": None, "unit": "%", "supplemental": 1.0,
           "reproduced": 1.1, "se": 0.1, "df": 5.0, "figure": "fig06"}
    columns, folded = glance_and_folded([row, {**row, "verdict": "not reproduced", "direction": "above",
                                                "cause": "unexplained"}])
    verdict = next(c for c in columns if c.key == "verdict")
    assert verdict.cell(row) == "**inconclusive**"
    assert verdict.cell({**row, "verdict": "not reproduced", "direction": "above"}) == "**not reproduced (above)**"
    titles = [[title for title, _ in cells] for _, cells in folded]
    assert "cause" not in titles[0] and "cause" in titles[1]


@pytest.mark.slow
def test_the_claims_page_starts_at_its_top_and_uses_the_width(smoke):
    """Snakemake's report centres its front page in a box of the window's height (the top
    of a long page cannot be scrolled to) and keeps it to a 32 rem column; the page's
    style undoes both. Seen in headless Chromium at 1400 px: without it, the page showed
    only its last notes and the table's top could not be reached; with it, the page opens
    on its title, and neither the page nor the table scrolls sideways.
    Caught: the style block removed from workflow/report/workflow.rst."""
    from snakemake_run import snakemake

    snakemake(smoke, "--report", "style-report.html", "--config", "budget=smoke")
    html = (smoke / "style-report.html").read_text()
    assert "div.h-screen.overflow-auto.items-center { align-items: flex-start; }" in html
