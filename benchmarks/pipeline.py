"""Where the time of the last pipeline run went: the summed seconds per rule, from its
Snakemake benchmark files (results/BUDGET/benchmarks/RULE/...tsv, one per job).

The last run is that of the newest Snakemake log (.snakemake/log/*.snakemake.log) that
is not a dry run's: only the benchmark files written since it started count, and its
wall time runs from the start its name records to its last timestamp. ``--json FILE``
also writes the numbers (with the machine, the commit and the date) for the documents
that quote them. ``--estimate [RATE]`` instead predicts a run of the budget from the
samples its jobs trace (the catalogue's plan), before running it: at each rule's rate in
the committed run's record (docs/results/run.json), or at RATE million samples per second.

    python benchmarks/pipeline.py [--budget default] [--all] [--json run.json]
    python benchmarks/pipeline.py --budget default --estimate [2.5]
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import json
import re
import subprocess
import sys
from pathlib import Path

from localbalance.host import machine

ROOT = Path(__file__).resolve().parents[1]
# Snakemake's timestamps in its log: "[Tue Dec 15 08:45:12 2026]"
STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$", re.M)


def last_run(workdir: Path) -> tuple[Path, dt.datetime, dt.datetime] | None:
    """(log, start, end) of the newest Snakemake log of a run that ran jobs (not a dry
    run), or None if there is none."""
    logs = sorted((workdir / ".snakemake/log").glob("*.snakemake.log"), key=lambda p: p.stat().st_mtime)
    for log in reversed(logs):
        text = log.read_text(errors="replace")
        stamps = [dt.datetime.strptime(" ".join(s.split()), "%a %b %d %H:%M:%S %Y") for s in STAMP.findall(text)]
        if stamps and "dry-run" not in text:
            try:   # the log is named after the run's start: 2026-12-15T085601.123456.snakemake.log
                start = dt.datetime.strptime(log.name.split(".")[0], "%Y-%m-%dT%H%M%S")
            except ValueError:
                start = stamps[0]
            return log, min(start, stamps[0]), stamps[-1]
    return None


def per_rule(folder: Path, since: float | None) -> dict[str, dict]:
    """rule -> {jobs, seconds (wall, summed), cpu_seconds (summed), max_rss_mb (largest)}
    of the benchmark files under ``folder`` written at or after ``since`` (a POSIX time;
    None: all). On a loaded machine the wall seconds grow and the CPU seconds do not."""
    rules: dict[str, dict] = {}
    for path in sorted(folder.rglob("*.tsv")):
        if since is not None and path.stat().st_mtime < since:
            continue
        rule = path.relative_to(folder).parts[0].removesuffix(".tsv")
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f, delimiter="\t"))
        entry = rules.setdefault(rule, {"jobs": 0, "seconds": 0.0, "cpu_seconds": 0.0, "max_rss_mb": 0.0})
        for row in rows:
            entry["jobs"] += 1
            entry["seconds"] += float(row["s"])
            entry["cpu_seconds"] += float(row["cpu_time"])
            rss = row.get("max_rss", "NA")
            if rss not in ("", "NA", "-"):
                entry["max_rss_mb"] = max(entry["max_rss_mb"], float(rss))
    return dict(sorted(rules.items(), key=lambda kv: -kv[1]["seconds"]))


def estimate(budget: str, rate: float | None) -> dict[str, tuple[int, float]]:
    """kind of job -> (jobs, samples) of a run of ``budget``, from the catalogue's plan
    (localbalance.pipeline.cluster.jobs), with the seconds they take at ``rate`` million
    samples per second, or (None) at each rule's rate in the committed run's record
    (cluster.RECORD, docs/results/run.json)."""
    from localbalance.pipeline import cluster
    from localbalance.pipeline.settings import read_config

    config = read_config(ROOT / "config/config.yaml")   # the schema's defaults filled in, as the rules see it
    if budget not in config["budgets"]:
        print(f"pipeline.py: --budget: no budget {budget!r} in config/config.yaml (it has "
              f"{', '.join(config['budgets'])})", file=sys.stderr)
        raise SystemExit(2)
    if rate is None:
        record = json.loads(cluster.RECORD.read_text())
        per_second = cluster.rates(config, record)
        at = f"the rates of the {record['budget']} run of {record['commit'][:12]} (its record)"
    else:
        per_second = dict.fromkeys(cluster.RULES, rate * 1e6)
        at = f"{rate:g} M samples/s"
    kinds: dict[str, list] = {}
    for job in cluster.jobs(config, budget):
        entry = kinds.setdefault(job.kind, [0, 0, 0.0])
        entry[0] += 1
        entry[1] += job.samples
        entry[2] += job.samples / per_second[job.rule]
    print(f"seconds at {at}")
    print(f"{'kind of job':<28} {'jobs':>5} {'G samples':>10} {'s':>10}")
    for kind, (jobs, samples, seconds) in kinds.items():
        print(f"{kind:<28} {jobs:>5} {samples / 1e9:>10.3f} {seconds:>10.0f}")
    total = [sum(v[i] for v in kinds.values()) for i in range(3)]
    print(f"{'total':<28} {total[0]:>5} {total[1] / 1e9:>10.3f} {total[2]:>10.0f}")
    return {k: (v[0], v[1]) for k, v in kinds.items()}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--budget", default="default", help="the budget of the run (default: default)")
    p.add_argument("--workdir", type=Path, default=ROOT, help="the workflow's folder (default: this checkout)")
    p.add_argument("--all", action="store_true", help="every benchmark file, not only the last run's")
    p.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    p.add_argument("--estimate", type=float, nargs="?", const=0.0, metavar="RATE",
                   help="predict a run of the budget instead: at each rule's rate in the committed run's "
                        "record (docs/results/run.json), or at RATE million samples per second")
    args = p.parse_args(argv)
    if args.estimate is not None:
        estimate(args.budget, args.estimate or None)
        return 0

    folder = args.workdir / "results" / args.budget / "benchmarks"
    if not folder.is_dir():
        print(f"pipeline.py: no benchmark files in {folder}; run the pipeline first", file=sys.stderr)
        return 2
    run = None if args.all else last_run(args.workdir)
    if not args.all and run is None:
        print(f"pipeline.py: no Snakemake log in {args.workdir / '.snakemake/log'}; use --all", file=sys.stderr)
        return 2
    since = None if run is None else run[1].timestamp()
    rules = per_rule(folder, since)
    total = sum(r["seconds"] for r in rules.values())
    cpu = sum(r["cpu_seconds"] for r in rules.values())
    print(f"{'rule':<20} {'jobs':>5} {'seconds':>9} {'share':>6} {'CPU s':>8} {'max RSS (MB)':>13}")
    for rule, r in rules.items():
        print(f"{rule:<20} {r['jobs']:>5} {r['seconds']:>9.1f} {r['seconds'] / total:>6.1%} "
              f"{r['cpu_seconds']:>8.1f} {r['max_rss_mb']:>13.0f}")
    print(f"{'total':<20} {sum(r['jobs'] for r in rules.values()):>5} {total:>9.1f} {'':>6} {cpu:>8.1f}")
    wall = None
    if run is not None:
        wall = (run[2] - run[1]).total_seconds()
        print(f"wall time of the run ({run[0].name}): {wall:.0f} s ({run[1]} to {run[2]})")
    if args.json:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=args.workdir, capture_output=True,
                                text=True).stdout.strip() or None
        data = {"budget": args.budget, "rules": rules, "summed_seconds": total, "summed_cpu_seconds": cpu,
                "wall_seconds": wall,
                "start": run and run[1].isoformat(), "end": run and run[2].isoformat(), "commit": commit,
                "machine": machine()}
        args.json.write_text(json.dumps(data, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
