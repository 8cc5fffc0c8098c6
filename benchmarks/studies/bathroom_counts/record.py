"""Copy the bathroom study's tables (a run of config.yaml beside this file) into the
package's data/studies/bathroom_counts/, with the record of that run: the commit, the
date, the machine, the command and the renders' validation, so that the claims can cite
its numbers (claims.yaml, `studies`).

    .venv/bin/snakemake fig09 fig10 --cores 2 --configfile config/config.yaml \
        benchmarks/studies/bathroom_counts/config.yaml --config budget=paper
    .venv/bin/python benchmarks/studies/bathroom_counts/record.py

Question: how far does the default budget's departure from the supplemental's counts
(M = 128 instead of 512, N = 8192 instead of 32768) move the bathroom's ε_rel per sample?
Answer: the claims table's notes on the bathroom's rows (docs/results.md), each read on
these tables beside the default run's.
"""

import datetime
import json
import shutil
from pathlib import Path

import yaml

from localbalance.host import machine
from localbalance.pipeline.plan import Settings, figure_of, validated
from localbalance.pipeline.plan import figures as figure_catalogue
from localbalance.claims.results_doc import commit
from localbalance.files.tables import read_table

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
OUT = ROOT / "src" / "localbalance" / "data" / "studies" / HERE.name
BUDGET = "paper"   # the study overrides the paper budget (config.yaml says why)


def main():
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    study = yaml.safe_load((HERE / "config.yaml").read_text())
    config = {**config, **{k: v for k, v in study.items() if k != "budgets"}, "budget": BUDGET}
    config["budgets"] = {**config["budgets"], **study["budgets"]}
    figures = figure_catalogue(Settings.of(validated(config)))
    stems = [figure_of(figures, shows, "bathroom").stem for shows in ("renders", "three_strategies")]
    rows = []
    OUT.mkdir(parents=True, exist_ok=True)
    for stem in stems:
        source = ROOT / "figures" / BUDGET / f"{stem}.csv"
        shutil.copyfile(source, OUT / source.name)
        rows += read_table(source)
    record = {
        "commit": commit(ROOT),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": machine(),
        "command": "snakemake fig09 fig10 --cores 2 --configfile config/config.yaml "
                   "benchmarks/studies/bathroom_counts/config.yaml --config budget=paper",
        "budget": study["budgets"][BUDGET],
        "renders": len(rows), "agree_with_ground_truth": sum(bool(r["valid"]) for r in rows),
        "note": "per-sample values only are read by the claims: the machine was shared while it ran, "
                "so its timed values are not comparable",
    }
    (OUT / "run.json").write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
