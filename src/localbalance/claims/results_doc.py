"""The record of a run and the results doc written from it.

- The record (``figures/{budget}/run.json``, rule ``run_record``): the run's jobs, from the
  start and end times Snakemake keeps for every output, the machine, the commit, the
  software of the renders and the validation against the ground truths.
- The doc (rule ``results_doc``): the run's claims, quantities, figure tables and record
  are copied into ``docs/results/`` (committed), and ``docs/results.md`` (every claim, the
  figures' numbers, the run) and ``docs/summary.md`` (what reproduces, a few lines for the
  README) are written from those copies alone, so that a test can check that the committed
  doc is what they give. ``python -m localbalance.claims.results_doc`` rewrites both from
  the copies (after a change of this module, or a new run), the README's copy of the
  summary, and the SLURM limits sized by the record (``pipeline.cluster --write``).
"""

from __future__ import annotations

import datetime
import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from ..files.atomic import write_text
from ..files.tables import markdown_table, read_table
from ..host import machine
from ..measure.columns import SUMMARY_COLUMNS
from ..vocabulary import Row, Stat
from .decide import tally
from .quantities import QUANTITIES_STEM
from .report import CLAIMS_STEM, glance_and_folded, rule_statement
from .spec import BY_RAYS, INCONCLUSIVE, NOT_REPRODUCED, OWN_GROUP, PER_SAMPLE, REPRODUCED, TIMED, load

DOC, SUMMARY, INPUTS = "docs/results.md", "docs/summary.md", "docs/results"
# the README quotes docs/summary.md between these lines (readme_with_summary)
README = "README.md"
README_BEGIN = "<!-- summary: docs/summary.md, as `.venv/bin/python -m localbalance.claims.results_doc` copies it -->"
README_END = "<!-- end of summary -->"
RUN = "run.json"
FIXED_INPUTS = (f"{CLAIMS_STEM}.csv", f"{QUANTITIES_STEM}.csv", RUN)
# The columns of the figure tables that the doc shows, where the table has them
SHOWN = ("name", "seeds", "epsilon_rel", "epsilon_rel_per_sample", "time_ratio", "rays_per_sample", "V")


def input_names(stems: Sequence[str]) -> list[str]:
    """The files of docs/results/: the claims', the quantities', the record, the figure tables."""
    return [*FIXED_INPUTS, *(f"{stem}.csv" for stem in stems)]


# ----------------------------------------------------------------------- the record of a run

def jobs(metadata: Callable[[str], object], roots: Sequence[str], exclude: Sequence[str] = ()) -> list[dict]:
    """The jobs that made the files and folders under ``roots``: ``metadata(path)`` is
    Snakemake's record of an output (None for what no rule wrote), which names the job
    (its rule and hash) and times the output (the job's start, the output's last change);
    one entry per job, from its first start to its last output, however many it had."""
    found: dict[tuple, dict] = {}
    for root in roots:
        for folder, dirs, names in os.walk(root):
            for name in dirs + names:
                path = os.path.join(folder, name)
                record = None if path in exclude else metadata(path)
                if record is None or record.starttime is None or record.endtime is None:
                    continue
                job = found.setdefault((record.rule, record.job_hash), {
                    "rule": record.rule, "start": record.starttime, "end": record.endtime})
                job["start"], job["end"] = min(job["start"], record.starttime), max(job["end"], record.endtime)
    return sorted(found.values(), key=lambda j: j["start"])


def busy_seconds(entries: Sequence[dict]) -> float:
    """The length of the union of the jobs' [start, end] intervals."""
    total, reach = 0.0, -float("inf")
    for e in sorted(entries, key=lambda e: e["start"]):
        start = max(e["start"], reach)
        if e["end"] > start:
            total += e["end"] - start
        reach = max(reach, e["end"])
    return total


def commit(folder: str | os.PathLike = ".") -> str:
    """The checkout's commit, with "+ local changes" when tracked files differ from it;
    ValueError where ``folder`` is no git checkout, as a published result names its commit."""
    def git(*args):
        return subprocess.run(["git", "-C", os.fspath(folder), *args], capture_output=True, text=True,
                              check=True).stdout.strip()

    try:
        head = git("rev-parse", "--short=12", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.CalledProcessError):
        raise ValueError(f"{os.fspath(folder)} is not a git checkout: a run record names the commit it comes "
                         f"from; allowed: a clone of the repository") from None
    return head + (" + local changes" if dirty else "")


def _iso(t: float) -> str:
    return datetime.datetime.fromtimestamp(t, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def run_record(budget: str, entries: Sequence[dict], software: dict, validation: Sequence[dict],
               workdir: str | os.PathLike = ".") -> dict:
    """The record of a run of ``budget`` from its jobs (``jobs``), the software of a render's stats.json
    and the rows of its validation table."""
    if not entries:
        raise ValueError("run_record: no job of this budget has Snakemake metadata; run `snakemake figures` first")
    by_rule: dict[str, dict] = {}
    for e in entries:
        r = by_rule.setdefault(e["rule"], {"jobs": 0, "seconds": 0.0})
        r["jobs"] += 1
        r["seconds"] = round(r["seconds"] + e["end"] - e["start"], 3)
    first, last = min(e["start"] for e in entries), max(e["end"] for e in entries)
    return {
        "budget": budget,
        "first_start": _iso(first), "last_end": _iso(last),
        "span_s": round(last - first, 1), "busy_s": round(busy_seconds(entries), 1),
        "jobs": len(entries), "by_rule": dict(sorted(by_rule.items(), key=lambda kv: -kv[1]["seconds"])),
        "commit": commit(workdir), "machine": machine(),
        "software": {k: software[k] for k in (Stat.VARIANT, Stat.MITSUBA, Stat.DRJIT)},
        "validation": {"renders": len(validation), "agree": sum(bool(r[Row.VALID]) for r in validation),
                       "largest_abs_z": max(abs(float(r[Row.Z])) for r in validation)},
    }


def write_run_record(path: str, log: str, budget: str, persistence, roots: Sequence[str],
                     validation: str) -> None:
    """Write the record of the run whose outputs lie under ``roots`` (rule run_record, in
    Snakemake's process: ``persistence`` is its workflow's record of every output)."""
    from snakemake.io import IOFile

    stats = next(Path(roots[0]).glob("groundtruth/*/*/stats.json"), None)
    if stats is None:
        raise ValueError(f"run_record: no ground truth under {roots[0]}")
    entries = jobs(lambda p: persistence.metadata(IOFile(p)), roots, exclude=[path, log])
    record = run_record(budget, entries, json.loads(stats.read_text()), read_table(validation))
    write_text(path, json.dumps(record, indent=2) + "\n")
    write_text(log, f"{record['jobs']} jobs, {record['span_s']} s from the first start to the last end\n")


# ----------------------------------------------------------------------- the results doc

def _duration(seconds: float) -> str:
    minutes, s = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return (f"{hours} h " if hours else "") + f"{minutes} min {s} s"


def _counted(counts: dict[str, int]) -> str:
    """"d of n decided (a reproduced, b not reproduced), c inconclusive": decided is
    reproduced or not reproduced."""
    n = sum(counts.values())
    decided = counts[REPRODUCED] + counts[NOT_REPRODUCED]
    parts = [f"{counts[REPRODUCED]} reproduced"] + [f"{counts[NOT_REPRODUCED]} not reproduced"] * bool(
        counts[NOT_REPRODUCED])
    text = f"{decided} of {n} decided ({', '.join(parts)})"
    return text + (f", {counts[INCONCLUSIVE]} inconclusive" if counts[INCONCLUSIVE] else "")


def summary(claims: Sequence[dict], run: dict) -> str:
    """What reproduces: the distinct claims' verdicts per reading, per sample first (the
    method, free of any clock), timed (this run's machine) and by rays; the artifact's own
    apart; then per group."""
    m = run["machine"]
    paper = [r for r in claims if r["group"] != OWN_GROUP]
    left_out = len(paper) - sum(tally(paper).values())

    def of(rows, reading, kind=None):
        return tally([r for r in rows if r["reading"] == reading and kind in (None, r["kind"])])

    def line(reading, what):
        counts = of(paper, reading)
        return (f"- {what}: {_counted(counts)}; the orderings {_counted(of(paper, reading, 'ordering'))}, "
                f"the sizes {_counted(of(paper, reading, 'size'))}.")

    lines = [f"On the `{run['budget']}` budget (run of {run['last_end'][:10]}, commit {run['commit']}; "
             f"{_duration(run['span_s'])} on {m['cores']} cores of {m['processor']}), the supplemental's "
             f"distinct claims, by how their cost is read ({left_out} of its {len(paper)} rows re-read "
             f"another row's claim, or are not comparable, not applicable, true by construction or read "
             f"two ways by the supplemental's own numbers, and are not counted):", "",
             line(PER_SAMPLE, "Per sample, the method free of any clock"),
             line(TIMED, f"Timed, by this run's {m['processor']} (time ratios move between runs)"),
             line(BY_RAYS, "By rays, a cost free of the machine")]
    own = [r for r in claims if r["group"] == OWN_GROUP]
    if own:
        lines.append(f"- The artifact's own claims: {_counted(tally(own))}.")
    lines.append("")
    for group in dict.fromkeys(r["group"] for r in claims):
        counts = tally([r for r in claims if r["group"] == group])
        lines.append(f"- {group}: " + (_counted(counts) if sum(counts.values()) else
                                        "no distinct claim of its own (its rows re-read others')") + ".")
    return "\n".join(lines) + "\n"


def render(folder: str | os.PathLike) -> tuple[str, str]:
    """docs/results.md and docs/summary.md from the copies of a run's files in ``folder``."""
    folder = Path(folder)
    run = json.loads((folder / RUN).read_text(encoding="utf-8"))
    claims = read_table(folder / FIXED_INPUTS[0])
    tables = {p.stem: read_table(p) for p in sorted(folder.glob("fig*.csv"))}
    brief = summary(claims, run)
    m, s = run["machine"], run["software"]
    v = run["validation"]
    rules = ", ".join(f"{rule} {r['jobs']} ({_duration(r['seconds'])})" for rule, r in run["by_rule"].items())
    lines = [
        "# Results of one run", "",
        "<!-- Written by `.venv/bin/snakemake results_doc` (localbalance.claims.results_doc) from "
        "docs/results/; do not edit. -->", "",
        f"The supplemental's claims decided on one run of `.venv/bin/snakemake figures --config "
        f"budget={run['budget']}`, "
        "from the run's own tables, copied into [results/](results/): no number on this page is "
        "typed by hand.", "",
        "## The run", "",
        "| | |", "|---|---|",
        f"| budget | `{run['budget']}` |",
        f"| date | {run['last_end']} (the last job's end) |",
        f"| commit | {run['commit']} |",
        f"| wall time | {_duration(run['span_s'])} from the first job's start to the last job's end "
        f"(the jobs were busy for {_duration(run['busy_s'])} of it) |",
        f"| jobs | {run['jobs']}: {rules} |",
        f"| machine | {m['system']}, {m['processor']}, {m['cores']} cores, {m['memory_gib']} GiB, "
        f"Python {m['python']} |",
        f"| renders | {s['variant']}, Mitsuba {s['mitsuba']}, Dr.Jit {s['drjit']} |",
        f"| validation | {v['agree']} of {v['renders']} renders and seeds agree with their scene's ground truth "
        f"(largest \\|z\\| {v['largest_abs_z']:.2f}) |", "",
        "## What reproduces", "", brief.rstrip(), "",
        "## Every claim", "",
        rule_statement(load()), "",
        "Rules and tolerances: `src/localbalance/data/claims.yaml`; what the supplemental states and what "
        "this artifact assumes where it is silent: `src/localbalance/data/supplemental.yaml`; the "
        f"quantities that no figure table has: [results/{QUANTITIES_STEM}.csv](results/{QUANTITIES_STEM}.csv).", "",
    ]
    for group in dict.fromkeys(r["group"] for r in claims):
        glance, folded = glance_and_folded([r for r in claims if r["group"] == group])
        lines += [f"### {group}", ""]
        lines += markdown_table([r for r, _ in folded], glance) + [""]
        lines += ["<details><summary>Each row's source, rule, cause and note</summary>", ""]
        lines += [f"- **#{r['id']}** " + "; ".join(f"*{t}*: {v}" for t, v in cells) for r, cells in folded]
        lines += ["", "</details>", ""]
    lines += ["## The figures' tables", "",
              "Mean ± standard error over the seeds (ε_rel over the reference of the same seed).", ""]
    for stem, rows in tables.items():
        keys = SHOWN if len({r[Row.SCENE] for r in rows}) == 1 else (Row.SCENE, *SHOWN)   # the film study's scenes
        shown = [c for c in SUMMARY_COLUMNS if c.key in keys and c.key in rows[0]]
        lines += [f"### {stem}", ""] + markdown_table(rows, shown) + [""]
    return "\n".join(lines).rstrip() + "\n", brief


def publish(inputs: Sequence[str | os.PathLike], folder: str | os.PathLike, doc: str | os.PathLike,
            brief: str | os.PathLike) -> None:
    """Copy a run's files into ``folder`` (docs/results/), then write the doc and the
    summary from those copies (rule results_doc)."""
    os.makedirs(folder, exist_ok=True)
    for path in inputs:
        shutil.copyfile(path, Path(folder) / Path(path).name)
    write(folder, doc, brief)


def write(folder: str | os.PathLike, doc: str | os.PathLike, brief: str | os.PathLike) -> None:
    text, short = render(folder)
    write_text(doc, text)
    write_text(brief, short)


def readme_with_summary(readme: str, brief: str) -> str:
    """The README's text with ``brief`` (docs/summary.md) between its two summary markers."""
    if readme.count(README_BEGIN) != 1 or readme.count(README_END) != 1:
        raise ValueError(f"{README}: needs the lines {README_BEGIN!r} and {README_END!r} once each")
    head, rest = readme.split(README_BEGIN + "\n", 1)
    return head + README_BEGIN + "\n" + brief + README_END + rest.split(README_END, 1)[1]


if __name__ == "__main__":
    # rewrite what the committed record gives: the docs and the README's summary from
    # docs/results/, and the SLURM profile's limits and docs/pipeline.md's paper-budget table
    # from its run.json (pipeline.cluster --write)
    from ..pipeline import cluster

    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
    write(root / INPUTS, root / DOC, root / SUMMARY)
    readme = root / README
    write_text(readme, readme_with_summary(readme.read_text(encoding="utf-8"),
                                           (root / SUMMARY).read_text(encoding="utf-8")))
    cluster.main(["--write"])
