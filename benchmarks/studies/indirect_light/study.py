"""Study: the rebuilt indirect Cornell box with its reversed light at the original box's
height (y = 0.98; as built 0.75), everything else as built. README.md beside this file
gives the question and the answer of the recorded run.

It writes the scene (scenes/cornell-indirect/scene.xml with the light's translation along
y changed, and nothing else) into the run's own working directory,
results/studies/indirect_light/, where the pipeline finds it as scenes/cornell-indirect/;
runs the pipeline there (`snakemake --directory`, the default budget, config.yaml beside
this file narrowing the run to that scene) for the tables that the scene's claims read:
Fig. 4's curves, Fig. 8's renders and the claims' quantities (its direct share of the
light); then records them into the package's data/studies/indirect_light/, with the
per-seed rows of its renders (validation.csv: a caption's best is chosen on the first
seed, claims/decide.py) and run.json (the commit, the command, the machine, the date,
the run's time, the validation). The claims decide the scene's per-sample rows on these
tables too (claims.yaml, `studies`).

    .venv/bin/python benchmarks/studies/indirect_light/study.py [--cores 2] [--dry-run] [--record-only]

It refuses (exit status 2) to run or record from a checkout with uncommitted changes
(a dry run excepted).
"""

from __future__ import annotations

import argparse
import json
import re
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(HERE.parent))
import studies  # noqa: E402  (benchmarks/studies/studies.py)

SCENE = "cornell-indirect"
BUDGET = "default"
OUT = ROOT / "src" / "localbalance" / "data" / "studies" / HERE.name
WORKDIR = ROOT / "results" / "studies" / HERE.name   # the run's working directory (git ignores results/)
BUILT, ORIGINAL = 0.75, 0.98   # the light's height as built, and the original box's
LIGHT = re.compile(r'(<shape type="rectangle" id="light">\s*<transform name="to_world">\s*<matrix value="'
                   r'(?:\S+ ){7})(\S+)')
TABLES = ("curves", "renders", "convergence")   # the figures whose renders the run makes


def at_height(text: str, y: float) -> str:
    """The scene XML with its light's translation along y set to ``y``."""
    found = LIGHT.search(text)
    if found is None or float(found.group(2)) != BUILT:
        raise ValueError(f"{SCENE}: no light at y = {BUILT} where the study expects it")
    return text[:found.start(2)] + f"{y:g}" + text[found.end(2):]


def write_scene() -> Path:
    """The study's scene in the working directory, rewritten only where it differs (so
    that a rerun reruns no render)."""
    path = WORKDIR / "scenes" / SCENE / "scene.xml"
    text = at_height((ROOT / "scenes" / SCENE / "scene.xml").read_text(), ORIGINAL)
    if not path.exists() or path.read_text() != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return path


def plan_of():
    from localbalance.pipeline.plan import build_plan

    return build_plan(studies.study_config(HERE / "config.yaml", BUDGET))


def targets(plan) -> list[str]:
    """The tables the run builds: the scene's curves and renders, and the claims' quantities."""
    from localbalance.claims.quantities import QUANTITIES_STEM
    from localbalance.pipeline.catalogue import figure_of

    stems = [figure_of(plan.figures, shows, SCENE).stem for shows in ("curves", "renders")]
    return [f"figures/{BUDGET}/{stem}.csv" for stem in (*stems, QUANTITIES_STEM)]


def command(plan, cores: int, dry_run: bool) -> list[str]:
    return [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(WORKDIR),
            "--configfile", str(ROOT / "config" / "config.yaml"), str(HERE / "config.yaml"),
            "--config", f"budget={BUDGET}", "--cores", str(cores), *(["-n"] if dry_run else []),
            "--", *targets(plan)]


def per_seed_rows(plan) -> list[dict]:
    """The rows of every render and seed of the run against its reference of the same
    seed and the ground truth (the pipeline's validation rows, untimed; the equal weights
    pooled over the references of the run's figures)."""
    from localbalance.measure.analysis import MeasuredRender, table_rows
    from localbalance.pipeline.names import parse
    from localbalance.pipeline.catalogue import figure_of

    results = str(WORKDIR / "results" / BUDGET)
    figs = [figure_of(plan.figures, shows, SCENE) for shows in TABLES]
    own = {(s, n) for f in figs for s, n in f.rows()}
    specs = {}
    for scene, name in own:
        for seed in plan.seeds(scene, name):
            specs[scene, seed, name] = MeasuredRender(
                scene, name, seed, plan.render_folder(results, scene, seed, name),
                plan.render_folder(results, scene, seed, parse(name).reference),
                [plan.render_folder(results, scene, seed, ref) for ref in plan.equal_weights(scene, seed, name)
                 if (scene, ref) in own],
                f"{results}/groundtruth/{scene}/global", None, None)
    return table_rows([specs[k] for k in sorted(specs)], plan.settings.false_alarm_rate, summarised=False)


def record(plan, commit: str, cmd: list[str]) -> dict:
    from localbalance.claims.quantities import VALIDATION_STEM
    from localbalance.files.tables import read_table, write_table
    from localbalance.host import machine
    from localbalance.measure.analysis import z_threshold
    from localbalance.measure.columns import VALIDATION_COLUMNS

    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.iterdir():
        if old.suffix in (".csv", ".md", ".tex"):
            old.unlink()
    tables = {}
    for target in targets(plan):
        source = WORKDIR / target
        for ext in (".csv", ".md"):
            shutil.copyfile(source.with_suffix(ext), OUT / source.with_suffix(ext).name)
        tables[source.stem] = read_table(source)
    rows = per_seed_rows(plan)
    rate = plan.settings.false_alarm_rate
    write_table(rows, VALIDATION_COLUMNS, OUT / VALIDATION_STEM,
                f"{SCENE} with its light at y = {ORIGINAL:g}: every render and seed of the study against its "
                f"reference of the same seed and the ground truth (z: image mean luminance, agrees when "
                f"|z| < {z_threshold(rate):.2f}); benchmarks/studies/{HERE.name}/study.py")
    (OUT / f"{VALIDATION_STEM}.tex").unlink()   # the tables' CSV and Markdown, as the others
    share = next(r for r in tables["claim_quantities"] if r["scene"] == SCENE and r["name"] == "groundtruth")
    summary = list({(r["scene"], r["name"]): r for stem, t in tables.items() if stem != "claim_quantities"
                    for r in t}.values())   # each render once (Fig. 8's are among Fig. 4's)
    relative = [cmd[0] if i == 0 else str(Path(a).relative_to(ROOT)) if a.startswith(str(ROOT)) else a
                for i, a in enumerate(cmd)]
    run = {
        "commit": commit,
        "command": f".venv/bin/python benchmarks/studies/{HERE.name}/study.py",
        "snakemake": shlex.join(["snakemake", *relative[3:]]),
        "date": studies.now(),
        "machine": machine(),
        "change": f"{SCENE}'s reversed light at y = {ORIGINAL:g} (as built {BUILT:g}), everything else as built",
        "budget": BUDGET,
        "tables": sorted(p.name for p in OUT.glob("*.csv")),
        "direct_light_share": {"value": share["direct_light_share"], "se": share["direct_light_share_se"]},
        "direct_pixel_share": {"value": share["direct_pixel_share"], "se": share["direct_pixel_share_se"]},
        "renders": len(summary), "agree_with_ground_truth": sum(bool(r["valid"]) for r in summary),
        "renders_and_seeds": len(rows), "agree_per_seed": sum(bool(r["valid"]) for r in rows),
        "time": studies.run_time(WORKDIR, BUDGET),
        "note": "the claims read its per-sample values only: the machine was shared while it ran, so its "
                "timed values (the timing stage's ratios) are not comparable",
    }
    (OUT / "run.json").write_text(json.dumps(run, indent=2) + "\n")
    return run


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cores", type=int, default=2, help="Snakemake's --cores (default %(default)s)")
    parser.add_argument("--dry-run", action="store_true", help="show the jobs (snakemake -n); record nothing")
    parser.add_argument("--record-only", action="store_true", help="record a finished run without running it")
    args = parser.parse_args(argv)
    commit = None if args.dry_run else studies.clean_commit(ROOT)
    plan = plan_of()
    write_scene()
    cmd = command(plan, args.cores, args.dry_run)
    if not args.record_only:
        print(shlex.join(cmd), flush=True)
        start = time.monotonic()
        done = subprocess.run(cmd)
        if done.returncode or args.dry_run:
            return done.returncode
        print(f"study.py: the run took {time.monotonic() - start:.0f} s", flush=True)
    if studies.clean_commit(ROOT) != commit:
        print("study.py: the checkout moved to another commit during the run; rerun it", file=sys.stderr)
        return 2
    print(json.dumps(record(plan, commit, cmd), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
