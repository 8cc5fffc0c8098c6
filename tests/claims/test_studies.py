"""The committed studies' scripts (benchmarks/studies/): a record only from a clean
checkout, each study's configuration builds a plan with the tables the claims read, and
the indirect light's scene differs from the built one in the light's height alone."""

from __future__ import annotations

import importlib.util
import re
import subprocess
from pathlib import Path

import pytest

from localbalance.pipeline.names import parse
from localbalance.pipeline.catalogue import figure_of
from localbalance.pipeline.plan import build_plan

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "benchmarks" / "studies"


def _module(path: Path):
    spec = importlib.util.spec_from_file_location(f"study_{path.parent.name}_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


studies = _module(STUDIES / "studies.py")


def _git(folder: Path, *args: str) -> None:
    subprocess.run(["git", "-C", str(folder), "-c", "user.name=tests", "-c", "user.email=tests@localhost", *args],
                   check=True, capture_output=True)


def test_a_study_is_recorded_from_a_clean_commit_only(tmp_path, capsys):
    """The commit of a clean checkout; a changed file, an untracked one, or no checkout at
    all: one line naming it, exit status 2. Caught: "<commit> + local changes" recorded."""
    with pytest.raises(SystemExit) as stop:
        studies.clean_commit(tmp_path, "record.py")
    assert stop.value.code == 2 and "is not a git checkout" in capsys.readouterr().err
    _git(tmp_path, "init", "-q")
    (tmp_path / "a.txt").write_text("a")
    _git(tmp_path, "add", "a.txt")
    _git(tmp_path, "commit", "-q", "-m", "a")
    assert re.fullmatch(r"[0-9a-f]{40}", studies.clean_commit(tmp_path, "record.py"))
    for change in (lambda: (tmp_path / "a.txt").write_text("b"), lambda: (tmp_path / "new.txt").write_text("c")):
        _git(tmp_path, "checkout", "-q", "--", "a.txt")
        change()
        with pytest.raises(SystemExit) as stop:
            studies.clean_commit(tmp_path, "record.py")
        err = capsys.readouterr().err
        assert stop.value.code == 2 and err.count("\n") == 1 and err.startswith("record.py: ") and "uncommitted" in err


def test_each_study_configuration_builds_the_tables_it_records():
    """The overlays merged as Snakemake merges them (mappings key by key) build a plan with
    the figures whose tables each study records. Caught: the bathroom's overlay with the
    learners' render_spp, whose DAG did not build; a shallow merge that kept fig11 alone."""
    bathroom = build_plan(studies.study_config(STUDIES / "bathroom_counts" / "config.yaml", "paper"))
    assert list(bathroom.settings.scenes) == ["bathroom"]
    for shows in ("renders", "three_strategies"):
        assert figure_of(bathroom.figures, shows, "bathroom") is not None
    for plan in (bathroom, build_plan(studies.study_config(STUDIES / "indirect_light" / "config.yaml", "default"))):
        for scene, name in plan.display_renders:   # as the DAG's measured_jobs("display") reads them
            for n in (name, parse(name).reference):
                plan.display_job_folder("R", scene, n)
    study = _module(STUDIES / "indirect_light" / "study.py")
    plan = study.plan_of()
    assert plan.settings.budget_name == "default" and list(plan.settings.scenes) == ["cornell-indirect"]
    assert [Path(t).name for t in study.targets(plan)] == [
        "fig04_efficiency_cornell_indirect.csv", "fig08_renders_cornell_indirect.csv", "claim_quantities.csv"]


def test_the_indirect_light_scene_moves_the_light_alone():
    """The study's scene is the built one with one number changed, the light's y (0.75 →
    0.98); a scene without the light where the study expects it is an error."""
    study = _module(STUDIES / "indirect_light" / "study.py")
    built = (ROOT / "scenes" / "cornell-indirect" / "scene.xml").read_text()
    moved = study.at_height(built, study.ORIGINAL)
    changed = [(a, b) for a, b in zip(built.split(), moved.split()) if a != b]
    assert len(built.split()) == len(moved.split()) and changed == [("0.75", "0.98")]
    with pytest.raises(ValueError, match="no light at y = 0.75"):
        study.at_height(moved, study.ORIGINAL)
