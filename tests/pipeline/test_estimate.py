"""The README's estimate of a run (benchmarks/pipeline.py --estimate), run as written."""

import re
import subprocess
import sys

from localbalance.pipeline import cluster
from localbalance.pipeline.settings import ROOT, read_config

COMMAND = re.compile(r"\.venv/bin/python (benchmarks/pipeline\.py --estimate(?: [0-9.]+)?)")


def test_the_readmes_estimate_runs_and_counts_the_plans_samples():
    """The command the README gives exits 0, and its total is the samples of the default
    budget's jobs in the catalogue's plan (with the schema's defaults: it stopped at
    KeyError 'learner_strategies' when it read config.yaml without them).
    Caught: the configuration read with yaml.safe_load alone (KeyError, exit 1)."""
    (command,) = COMMAND.findall((ROOT / "README.md").read_text(encoding="utf-8"))
    out = subprocess.run([sys.executable, *command.split()], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    (total,) = [line.split() for line in out.stdout.splitlines() if line.startswith("total")]
    jobs = cluster.jobs(read_config(ROOT / "config" / "config.yaml"), "default")
    assert int(total[1]) == len(jobs)
    assert float(total[2]) == round(sum(j.samples for j in jobs) / 1e9, 3)


def test_the_estimate_at_the_records_rates_gives_back_its_seconds():
    """Without a RATE, each job takes its rule's rate in the committed default run's record,
    so the default budget's estimate is that run's summed seconds of those rules.
    Caught: one mean rate for every rule (the total kept, the rules' shares moved: the
    timing's seconds off)."""
    import json

    record = json.loads(cluster.RECORD.read_text())
    out = subprocess.run([sys.executable, "benchmarks/pipeline.py", "--estimate"], cwd=ROOT,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rows = {line[:28].strip(): line.split() for line in out.stdout.splitlines()[2:]}
    assert float(rows["total"][-1]) == round(sum(record["by_rule"][r]["seconds"] for r in cluster.RULES))
    assert float(rows["timing"][-1]) == round(record["by_rule"]["timing"]["seconds"])


def test_an_unknown_budget_is_one_line_and_exit_2():
    """Caught: no check of --budget (a KeyError's traceback, exit 1)."""
    out = subprocess.run([sys.executable, "benchmarks/pipeline.py", "--estimate", "1.8", "--budget", "nosuch"],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.count("\n") == 1 and "'nosuch'" in out.stderr and "default" in out.stderr
