"""The cluster jobs of a budget and what they need: the samples each render, batch,
ground-truth and timing job traces (the catalogue's plan), the hours they take at the
throughput a run measured (its record, docs/results/run.json), and the SLURM runtime and
memory of each rule, with a safety factor (profiles/slurm/config.yaml, docs/pipeline.md).

    python -m localbalance.pipeline.cluster [--budget paper]   # print the estimate
    python -m localbalance.pipeline.cluster --write            # and write the profile, the doc
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path


from ..vocabulary import ILLUMINATIONS
from .names import parse
from .plan import build_plan, lattice, series_pixels
from .settings import ROOT, read_config

RECORD = ROOT / "docs/results/run.json"        # the run whose throughput sizes the jobs
SIZES = ROOT / "profiles/slurm/job_sizes.json"  # benchmarks/job_size.py's measurements
PROFILE = ROOT / "profiles/slurm/config.yaml"
DOC = ROOT / "docs/pipeline.md"
MARKERS = ("<!-- cluster estimate: start (python -m localbalance.pipeline.cluster --write) -->",
           "<!-- cluster estimate: end -->")
# A job's SLURM limits are its prediction times SAFETY: the record's rates are averages over
# a rule's jobs on a machine that others shared, and a job the limit ends is lost whole.
SAFETY = 3.0
# the least SLURM limits of a job: 10 minutes (its start-up) and 1000 MB (above the fixed
# part of a process that benchmarks/job_size.py measured)
MIN_RUNTIME, MIN_MEM_MB = 10, 1000
RULES = ("render", "render_batch", "groundtruth", "groundtruth_film", "timing")


@dataclass(frozen=True)
class Job:
    rule: str
    kind: str        # a finer class than the rule (benchmarks/pipeline.py --estimate's rows)
    name: str        # what it renders (scene, seed, series, group ...)
    samples: int     # samples it traces
    pixels: int      # of the lattice it renders


def jobs(config: dict, budget: str) -> list[Job]:
    """Every render, batch, ground-truth and timing job of ``budget``, with its samples."""
    plan = build_plan({**config, "budget": budget})
    b = plan.budget
    pixels = b.pixels
    out = []
    for scene, seed, series in plan.jobs:
        r = parse(series)
        kind = "render: references" if r.learning == "none" else f"render: M = {r.M}"
        out.append(Job("render", kind, f"{scene}/seed{seed}/{series}", plan.samples(series),
                       series_pixels(series, b)))
    for (scene, seed, group), series in plan.batches.items():
        out.append(Job("render_batch", f"render_batch: {group}", f"{scene}/seed{seed}/{group}",
                       sum(plan.samples(s) for s in series), max(series_pixels(s, b) for s in series)))
    if plan.display is not None:
        shown = plan.display_budget.pixels
        for scene, series in plan.display_jobs:
            out.append(Job("render", "render: display", f"{scene}/display/{series}", plan.display_samples(series),
                           shown))
        for (scene, group), series in plan.display_batches.items():
            out.append(Job("render_batch", f"render_batch: display {group}", f"{scene}/display/{group}",
                           sum(plan.display_samples(s) for s in series), shown))
    for scene in plan.settings.scenes:
        for illumination in ILLUMINATIONS:
            out.append(Job("groundtruth", "groundtruth (path)", f"{scene}/{illumination}", b.groundtruth_spp * pixels, pixels))
            if plan.display is not None:
                out.append(Job("groundtruth", "groundtruth (path): display", f"{scene}/display/{illumination}",
                               plan.display.groundtruth_spp * shown, shown))
    film_pixels = b.film_study.lattice ** 2
    for scene, film in plan.film_groundtruths:
        out.append(Job("groundtruth_film", "groundtruth_film (path)", f"{scene}/f{film}",
                       b.film_groundtruth_spp * film_pixels, film_pixels))
    render_spp = b.timing.render_spp
    rounds = b.timing.max_rounds or b.timing.rounds   # a job's limit: its most rounds
    timed: dict[tuple[str, str], int] = {}   # (scene, unit) -> samples per pixel of its timing job
    for key, names in plan.timings.items():
        for series in dict.fromkeys(parse(n).series for n in names):
            N = lattice(series, b)[0]
            ks = sorted({parse(n).K or 0 for n in names if parse(n).series == series})
            M = parse(series).M or 0
            per_round = max(ks) * M + sum(min(N - k * M, render_spp or N) for k in ks)
            warm_up = ks[0] * M + min(N - ks[0] * M, render_spp or N)   # each run at its first K
            timed[key] = timed.get(key, 0) + rounds * per_round + warm_up
    for (scene, unit), per_pixel in timed.items():
        out.append(Job("timing", "timing", f"{scene}/{unit}", per_pixel * pixels, pixels))
    return out


def rates(config: dict, record: dict) -> dict[str, float]:
    """rule -> samples per second of wall time per job, on the record's run: the samples of
    its budget's jobs of the rule over the seconds the record gives them."""
    samples: dict[str, int] = {}
    for job in jobs(config, record["budget"]):
        samples[job.rule] = samples.get(job.rule, 0) + job.samples
    return {rule: samples[rule] / record["by_rule"][rule]["seconds"] for rule in RULES}


def memory_model(sizes: dict) -> dict[str, tuple[float, float]]:
    """rule -> (MB, MB per lattice pixel): the line through the peak memory (max RSS) that
    benchmarks/job_size.py measured of the rule's largest job on two lattices. The timing
    stage, which re-renders one render at a time, takes the renders' line."""
    model = {}
    for rule, entry in sizes["rules"].items():
        (p0, m0), (p1, m1) = sorted((r["pixels"], r["max_rss_mb"]) for r in entry["runs"])
        slope = max((m1 - m0) / (p1 - p0), 0.0)
        model[rule] = (m0 - slope * p0, slope)
    if "render" in model:
        model["timing"] = model["render"]
    return model


def measured_hours(entry: dict) -> float:
    """The hours of a measured job (benchmarks/job_size.py) at the budget's lattice: those
    of its finer lattice in proportion to the pixels (its samples per pixel are the same)."""
    run = max(entry["runs"], key=lambda r: r["pixels"])
    return run["seconds"] * entry["pixels_at_budget"] / run["pixels"] / 3600


def estimate(config: dict, budget: str, record: dict, sizes: dict | None) -> dict[str, dict]:
    """rule -> jobs, samples, predicted hours (on the record's machine), its largest job,
    and its SLURM runtime (minutes) and memory (MB): the largest job's, times SAFETY. The
    largest job's time is the longer of the record's rate and, where it was measured, its
    measured time."""
    rate = rates(config, record)
    measured = sizes["rules"] if sizes and sizes["budget"] == budget else {}
    model = memory_model(sizes) if sizes else {}
    out = {}
    for rule in RULES:
        rule_jobs = [j for j in jobs(config, budget) if j.rule == rule]
        if not rule_jobs:
            continue
        largest = max(rule_jobs, key=lambda j: j.samples)
        seconds = sum(j.samples for j in rule_jobs) / rate[rule]
        longest = largest.samples / rate[rule]
        if rule in measured and measured[rule]["job"] == largest.name:
            longest = max(longest, measured_hours(measured[rule]) * 3600)
        entry = {"jobs": len(rule_jobs), "samples": sum(j.samples for j in rule_jobs), "hours": seconds / 3600,
                 "core_hours": seconds / 3600 * record["machine"]["cores"], "largest": largest.name,
                 "largest_samples": largest.samples, "largest_hours": largest.samples / rate[rule] / 3600,
                 "runtime": max(MIN_RUNTIME, math.ceil(longest * SAFETY / 60))}
        if rule in model:
            base, per_pixel = model[rule]
            entry["mem_mb"] = max(MIN_MEM_MB, math.ceil((base + per_pixel * max(j.pixels for j in rule_jobs)) * SAFETY))
        out[rule] = entry
    return out


def table(budget: str, est: dict[str, dict], record: dict) -> str:
    m = record["machine"]
    lines = [f"The `{budget}` budget at the throughput of the committed `{record['budget']}` run "
             f"(`{RECORD.relative_to(ROOT)}` names its commit and date; {m['cores']} cores of {m['processor']}, "
             f"{record['software']['variant']}); a job's SLURM limits are "
             f"its largest job's time times {SAFETY:g} (the prediction, or the measured time below where longer):", "",
             "| rule | jobs | G samples | hours | core-hours | largest job | its hours | runtime (min) | mem_mb |",
             "|---|---|---|---|---|---|---|---|---|"]
    for rule, e in est.items():
        lines.append(f"| `{rule}` | {e['jobs']} | {e['samples'] / 1e9:.1f} | {e['hours']:.1f} | {e['core_hours']:.1f} "
                     f"| `{e['largest']}` | {e['largest_hours']:.1f} | {e['runtime']} | {e.get('mem_mb', '')} |")
    total = sum(e["hours"] for e in est.values())
    lines.append(f"| total | {sum(e['jobs'] for e in est.values())} | "
                 f"{sum(e['samples'] for e in est.values()) / 1e9:.1f} | {total:.1f} | "
                 f"{sum(e['core_hours'] for e in est.values()):.1f} | | | | |")
    return "\n".join(lines)


def sizes_table(sizes: dict) -> str:
    """The measured jobs (benchmarks/job_size.py) and their extrapolation to the budget's
    lattice: the time in proportion to the pixels, the memory along its line."""
    m, model = sizes["machine"], memory_model(sizes)
    lines = [f"Measured by `benchmarks/job_size.py` (`{SIZES.relative_to(ROOT)}` names its commit and date; "
             f"{m['cores']} cores of {m['processor']}, {sizes['variant']}): the largest job of each rule at the "
             f"`{sizes['budget']}` budget's counts on two coarse lattices, and extrapolated to the budget's:", "",
             "| rule | job | lattice pixels | seconds | max RSS (MB) | budget's pixels | hours | MB |",
             "|---|---|---|---|---|---|---|---|"]

    def cells(runs, key, form):
        return ", ".join(format(r[key], form) for r in runs)

    for rule, entry in sizes["rules"].items():
        base, per_pixel = model[rule]
        runs = sorted(entry["runs"], key=lambda r: r["pixels"])
        pixels = entry["pixels_at_budget"]
        hours = measured_hours(entry)
        lines.append(f"| `{rule}` | `{entry['job']}` | {cells(runs, 'pixels', 'd')} | {cells(runs, 'seconds', '.0f')} "
                     f"| {cells(runs, 'max_rss_mb', '.0f')} | {pixels} | {hours:.1f} | {base + per_pixel * pixels:.0f} |")
    return "\n".join(lines)


def doc_text(budget: str, est: dict[str, dict], record: dict, sizes: dict | None) -> str:
    """docs/pipeline.md's text between MARKERS: the estimate, and the measured jobs."""
    text = table(budget, est, record)
    if sizes and sizes["budget"] == budget:
        text += "\n\n" + sizes_table(sizes)
    return text


def write_profile(path: Path, est: dict[str, dict]) -> None:
    """The runtime and mem_mb of every rule in the profile's set-resources, rewritten."""
    profile = path.read_text()
    for rule, e in est.items():
        block = re.search(rf"(?m)^  {rule}:\n((?:    .*\n)+)", profile)
        if block is None:
            raise ValueError(f"{path}: no set-resources entry for {rule}")
        body = re.sub(r"(?m)^    runtime: .*$", f"    runtime: {e['runtime']}", block[1])
        if "mem_mb" in e:
            body = re.sub(r"(?m)^    mem_mb: .*$", f"    mem_mb: {e['mem_mb']}", body)
        profile = profile[:block.start(1)] + body + profile[block.end(1):]
    path.write_text(profile)


def write_doc(path: Path, text: str) -> None:
    doc = path.read_text()
    start, end = doc.index(MARKERS[0]) + len(MARKERS[0]), doc.index(MARKERS[1])
    path.write_text(doc[:start] + "\n" + text + "\n" + doc[end:])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--budget", default="paper", help="the budget to size (default: paper)")
    p.add_argument("--write", action="store_true",
                   help=f"write the runtimes and memory into {PROFILE.relative_to(ROOT)} and the table into "
                        f"{DOC.relative_to(ROOT)}")
    args = p.parse_args(argv)
    config = read_config()
    if args.budget not in config["budgets"]:
        print(f"cluster: unknown budget {args.budget!r}; allowed: {', '.join(config['budgets'])}", file=sys.stderr)
        return 2
    record = json.loads(RECORD.read_text())
    sizes = json.loads(SIZES.read_text()) if SIZES.exists() else None
    est = estimate(config, args.budget, record, sizes)
    text = doc_text(args.budget, est, record, sizes)
    print(text)
    if args.write:
        write_profile(PROFILE, est)
        write_doc(DOC, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
