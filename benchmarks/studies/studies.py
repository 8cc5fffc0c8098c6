"""What the committed studies' scripts share (bathroom_counts/record.py,
indirect_light/study.py, se_calibration/study.py): the commit of a clean checkout, as a
study's record names the commit it was rendered from and is never recorded from
uncommitted changes; a study's configuration, its overlay merged into config/config.yaml
as Snakemake merges ``--configfile`` files; and the time its pipeline run took, from Snakemake's log and the
jobs' benchmark files (benchmarks/pipeline.py).
"""

from __future__ import annotations

import datetime
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import pipeline  # noqa: E402  (benchmarks/pipeline.py: the run's log and benchmark files)


def clean_commit(root: Path = ROOT, script: str | None = None) -> str:
    """The commit (40 hex digits) of the checkout at ``root``; where ``git status
    --porcelain`` lists anything (uncommitted changes, untracked files git does not
    ignore), or ``root`` is no checkout, one line on stderr and exit status 2."""
    name = script or Path(sys.argv[0]).name

    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                              check=True).stdout

    try:
        status, head = git("status", "--porcelain"), git("rev-parse", "HEAD").strip()
    except (OSError, subprocess.CalledProcessError):
        print(f"{name}: {root} is not a git checkout; a study is recorded from a commit of one", file=sys.stderr)
        raise SystemExit(2) from None
    changed = status.splitlines()
    if changed:
        print(f"{name}: {root} has uncommitted changes ({len(changed)} paths, the first {changed[0].strip()!r}); "
              f"a study is recorded from a commit: commit them and rerun from a clean checkout of it",
              file=sys.stderr)
        raise SystemExit(2)
    return head


def merged(base: dict, overlay: dict) -> dict:
    """``base`` updated with ``overlay`` recursively (mappings merged key by key, anything
    else replaced), as Snakemake merges a second ``--configfile`` into the first."""
    out = dict(base)
    for key, value in overlay.items():
        out[key] = merged(out.get(key) or {}, value) if isinstance(value, dict) else value
    return out


def study_config(overlay: Path, budget: str) -> dict:
    """config/config.yaml with a study's overlay merged in and ``budget`` chosen, checked
    against the workflow's schema (its defaults filled in), as the study's run sees it."""
    from localbalance.pipeline.settings import validated

    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    return validated({**merged(base, yaml.safe_load(overlay.read_text())), "budget": budget})


def run_time(workdir: Path, budget: str) -> dict:
    """The last (not dry) Snakemake run in ``workdir``: its wall seconds, from its log, and
    the summed seconds of each rule's jobs that it ran (their benchmark files)."""
    run = pipeline.last_run(workdir)
    if run is None:
        raise SystemExit(f"{Path(sys.argv[0]).name}: no Snakemake run is logged in {workdir}/.snakemake/log")
    log, start, end = run
    rules = pipeline.per_rule(workdir / "results" / budget / "benchmarks", start.timestamp())
    return {"log": log.name, "wall_seconds": round((end - start).total_seconds()),
            "by_rule": {rule: {"jobs": r["jobs"], "seconds": round(r["seconds"], 1),
                               "cpu_seconds": round(r["cpu_seconds"], 1)} for rule, r in rules.items()}}


def now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
