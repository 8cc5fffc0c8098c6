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
