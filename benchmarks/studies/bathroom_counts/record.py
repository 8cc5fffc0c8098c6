"""Copy the bathroom study's tables (a run of config.yaml beside this file) into the
package's data/studies/bathroom_counts/, with the record of that run: the commit, the
command, the date, the machine, the run's time and the renders' validation, so that the
claims can cite its numbers (claims.yaml, `studies`). README.md beside this file gives
the question and the answer of the recorded run.

    .venv/bin/snakemake fig09 fig10 --cores 2 --configfile config/config.yaml \\
        benchmarks/studies/bathroom_counts/config.yaml --config budget=paper
    .venv/bin/python benchmarks/studies/bathroom_counts/record.py

Run both in one clean checkout of a commit: it refuses (exit status 2) to record from a
checkout with uncommitted changes, as the record names the commit.
"""

import json
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(HERE.parent))
import studies  # noqa: E402  (benchmarks/studies/studies.py)

OUT = ROOT / "src" / "localbalance" / "data" / "studies" / HERE.name
BUDGET = "paper"   # the study overrides the paper budget (config.yaml says why)
COMMAND = ("snakemake fig09 fig10 --cores 2 --configfile config/config.yaml "
           "benchmarks/studies/bathroom_counts/config.yaml --config budget=paper")


def main() -> int:
    commit = studies.clean_commit(ROOT)
    from localbalance.files.tables import read_table
    from localbalance.host import machine
    from localbalance.pipeline.catalogue import figure_of
    from localbalance.pipeline.settings import Settings
    from localbalance.pipeline.catalogue import figures as figure_catalogue

    config = studies.study_config(HERE / "config.yaml", BUDGET)
    figures = figure_catalogue(Settings.of(config))
    stems = [figure_of(figures, shows, "bathroom").stem for shows in ("renders", "three_strategies")]
    rows = []
    OUT.mkdir(parents=True, exist_ok=True)
    for stem in stems:
        for ext in (".csv", ".md"):
            shutil.copyfile(ROOT / "figures" / BUDGET / f"{stem}{ext}", OUT / f"{stem}{ext}")
        rows += read_table(OUT / f"{stem}.csv")
    record = {
        "commit": commit,
        "command": f"{COMMAND}; .venv/bin/python benchmarks/studies/{HERE.name}/record.py",
        "date": studies.now(),
        "machine": machine(),
        "budget": config["budgets"][BUDGET],
        "tables": sorted(f"{stem}.csv" for stem in stems),
        "renders": len(rows), "agree_with_ground_truth": sum(bool(r["valid"]) for r in rows),
        "time": studies.run_time(ROOT, BUDGET),
        "note": "per-sample values only are read by the claims: the machine was shared while it ran, "
                "so its timed values are not comparable",
    }
    (OUT / "run.json").write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
