"""docs/extending.md's checklists, each followed in a copy of the workflow and no other edit:

- a scene made up here (a folder scenes/<name>/ and an entry in config/config.yaml): the
  smoke DAG plans its jobs and figures, and the smoke pipeline of that scene alone runs to
  its own figures, its renders agreeing with their ground truth;
- a learner made up here (an entry of LEARNERS, its name in the schema's enum, and in
  learner_comparison.learners to draw it): `localbalance render --learner` runs it, and
  the smoke DAG renders it for the learners' figure;
- a stat made up here (a name in Stat, written by method/run.py): a render's stats.json
  holds it under that name;
- a kind of figure made up here (a module of figures/kinds/, a report caption, what a
  figure of it shows in pipeline/catalogue.py's SHOWS and the schema's enum, and a figure of it
  in config/config.yaml's figures): the smoke pipeline plans and draws that figure.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from localbalance.files.materials import EMITTER_ID, bsdf_id, load_materials
from snakemake_run import copy_workflow, planned, snakemake

ROOT = Path(__file__).resolve().parents[2]
NAME = "made-up-room"                    # the scene made up here, nowhere in the repository
SETTINGS = {"exposure": 0.5}
CURVES, RENDERS = "fig17", "fig18"       # its own figures
FIGURES = {CURVES: {"shows": "curves", "scene": NAME}, RENDERS: {"shows": "renders", "scene": NAME}}
SLUG = NAME.replace("-", "_")


def scene_xml() -> str:
    """A sphere on a floor under a square light, the BSDFs Table 1's (ids 1 and 6), no
    $resx/$resy: the pipeline sets the film size."""
    table = load_materials()

    def diffuse(material):
        return (f'<bsdf type="diffuse" id="{bsdf_id(material)}"><rgb name="reflectance" '
                f'value="{", ".join(map(str, table[material]["albedo"]))}"/></bsdf>')

    return f"""<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 1, 3.5" target="0, 0.4, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
            <rfilter type="box"/></film>
    </sensor>
    {diffuse("1")}
    {diffuse("6")}
    <bsdf type="diffuse" id="{EMITTER_ID}"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
    <shape type="rectangle" id="floor">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
        <ref id="{bsdf_id("1")}"/>
    </shape>
    <shape type="sphere" id="ball">
        <point name="center" value="0, 0.5, 0"/><float name="radius" value="0.5"/>
        <ref id="{bsdf_id("6")}"/>
    </shape>
    <shape type="rectangle" id="light">
        <transform name="to_world"><rotate x="1" angle="90"/><scale value="0.5"/><translate y="2.5"/></transform>
        <ref id="{EMITTER_ID}"/>
        <emitter type="area"><rgb name="radiance" value="12, 11, 10"/></emitter>
    </shape>
</scene>
"""


@pytest.fixture(scope="module")
def workflow(tmp_path_factory) -> Path:
    """A copy of the workflow, the checklist followed: the scene's folder beside the others,
    its name and settings in config/config.yaml."""
    wd = tmp_path_factory.mktemp("extending") / "wf"
    wd.mkdir()
    for name in ("Snakefile", "environment.yml"):
        shutil.copy(ROOT / name, wd)
    for folder in ("workflow", "config"):
        shutil.copytree(ROOT / folder, wd / folder, ignore=shutil.ignore_patterns("__pycache__"))
    (wd / "src").symlink_to(ROOT / "src")
    (wd / "scenes").mkdir()
    for folder in (ROOT / "scenes").iterdir():
        if folder.is_dir():
            (wd / "scenes" / folder.name).symlink_to(folder)
    # --- the checklist: a folder ...
    (wd / "scenes" / NAME).mkdir()
    (wd / "scenes" / NAME / "scene.xml").write_text(scene_xml())
    # --- ... and a config entry
    config_path = wd / "config" / "config.yaml"
    config = yaml.safe_load(config_path.read_text())
    config["scenes"].append(NAME)
    config["scene_settings"][NAME] = SETTINGS
    config["figures"].update(FIGURES)
    config_path.write_text(yaml.safe_dump(config, sort_keys=False))
    return wd


def test_the_smoke_dag_plans_a_made_up_scene(workflow):
    """A dry run of every figure plans the scene's ground truths, material ids, figures
    (its curves and renders as named in its entry) and its places in Figs. 1, 12, 14 and 15.

    Caught: the catalogue reading the entry's figure under another key ("render" for
    "renders": no fig18 planned, and nothing else failed), before the figures had their
    own map; since, the renders' slug left out (of ``Figure.slug``, now in ``catalogue.SHOWS``: the
    dry run fails)."""
    proc = snakemake(workflow, "-n", "figures", "--cores", "2", "--config", "budget=smoke")
    text = proc.stdout + proc.stderr
    for path in (f"results/smoke/groundtruth/{NAME}/direct", f"results/smoke/groundtruth/{NAME}/global",
                 f"results/smoke/scenes/{NAME}/material_ids.npy", f"results/smoke/renders/{NAME}/seed1/s2-none",
                 f"figures/smoke/{CURVES}_efficiency_{SLUG}.pdf",
                 f"figures/smoke/{RENDERS}_renders_{SLUG}.pdf"):
        assert path in text, f"not planned: {path}"


@pytest.mark.slow
def test_the_smoke_pipeline_of_a_made_up_scene_runs_to_its_figures(workflow, tmp_path):
    """The smoke budget with that scene alone, to its own figures (its curves and renders),
    Fig. 1 (its material ids) and the claims: every file is drawn, every render of the
    renders' figure agrees with its ground truth (the figure's table), and the scene gets
    the claims that need no value of the supplemental's, orderings and none of its sizes.

    Caught: the material-id job loading the scene with mi.load_file(resx=..., resy=...),
    which the committed scenes (they declare $resx/$resy) pass and a scene without them
    fails; and a size claim given to the scene ("a size claim needs the supplemental's
    value" stopped the claims rule)."""
    only = tmp_path / "only.yaml"
    only.write_text(yaml.safe_dump({"scenes": [NAME], "figures": {"fig11": {"shows": "convergence", "scene": NAME}}}))
    curves, renders = f"{CURVES}_efficiency_{SLUG}", f"{RENDERS}_renders_{SLUG}"
    snakemake(workflow, "fig01", CURVES, RENDERS, "claims", "--cores", "2",
              "--config", "budget=smoke", "--configfile", str(only))
    figures = workflow / "figures" / "smoke"
    for stem in (curves, renders, "fig01_scenes"):
        assert (figures / f"{stem}.pdf").stat().st_size > 0, stem
    with open(figures / f"{renders}.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows and {r["scene"] for r in rows} == {NAME}
    bad = [(r["name"], r["z_max"]) for r in rows if r["valid"] != "True"]
    assert not bad, f"renders that disagree with their ground truth: {bad}"
    with open(figures / "claims.csv", newline="") as f:
        claims = list(csv.DictReader(f))
    assert claims and not any(s in r["claim"] for r in claims for s in ("cornell", "statue", "bathroom"))
    assert any("above the reference" in r["claim"] for r in claims)
    assert not any(r["kind"].startswith("size") for r in claims)


# --- a learner -----------------------------------------------------------------------------

LEARNER = "grid-made-up"   # a learner made up here: the grid's estimate, pooled
LEARNER_SPEC = f'    "{LEARNER}": Spec("grid", pooled=True, summary="made up by tests/workflow/test_extending.py"),\n'
SCHEMA_ENUM = "enum: [newton, newton-pooled, grid, grid-reuse, grid-reuse-pooled, adam, newton-cv]"
# a stat made up here, and where method/run.py's measure writes it
STAT_NAME, STAT_KEY = "MADE_UP", "made_up_stat"
STAT_WRITTEN = "        Stat.V: V, Stat.V_IMAGE: V_img, Stat.V_RENDER: V_render,\n"


def edit(path: Path, old: str, new: str) -> None:
    """Replace the one ``old`` of ``path`` (a checklist's step), failing where the file no
    longer has it: the checklist then names a place that moved."""
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{path}: the checklist's place {old!r} is not there once"
    path.write_text(text.replace(old, new), encoding="utf-8")


@pytest.fixture(scope="module")
def extended(tmp_path_factory) -> Path:
    """A copy of the workflow and the package with the learner's and the stat's checklists
    followed."""
    wd = copy_workflow(tmp_path_factory.mktemp("extended") / "wf", copy_src=True)
    src = wd / "src" / "localbalance"
    # the learner: 1. an entry of LEARNERS; 2. its name in the schema's enum; to draw it,
    # learner_comparison.learners
    edit(src / "learning/learners.py", '    "adam": Spec(', LEARNER_SPEC + '    "adam": Spec(')
    edit(wd / "workflow/schemas/config.schema.yaml", SCHEMA_ENUM, SCHEMA_ENUM[:-1] + f", {LEARNER}]")
    config_path = wd / "config" / "config.yaml"
    config = yaml.safe_load(config_path.read_text())
    config["learner_comparison"]["learners"].append(LEARNER)
    config_path.write_text(yaml.safe_dump(config, sort_keys=False))
    # the stat: 1. a name in Stat; 2. method/run.py's measure writes it
    edit(src / "vocabulary.py", '    V = "variance"  ', f'    {STAT_NAME} = "{STAT_KEY}"   # made up by the tests\n    V = "variance"  ')
    edit(src / "method/run.py", STAT_WRITTEN, STAT_WRITTEN.rstrip("\n") + f" Stat.{STAT_NAME}: float(N),\n")
    return wd


def localbalance(wd: Path, *args: str) -> subprocess.CompletedProcess:
    """`python -m localbalance ARGS` with the copy's package."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(wd / "src"), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "localbalance", *args], cwd=wd, env=env, capture_output=True,
                          text=True, timeout=300)


def test_a_made_up_learner_renders_and_the_learners_figure_plans_it(extended, tmp_path):
    """`localbalance render --learner` lists and runs the learner (its weights learned, in
    the region), and a dry run of the learners' figure renders it at every M and K.
    Caught: the enum step left out of the checklist (the configuration that draws it is
    refused by the schema)."""
    help_text = localbalance(extended, "render", "--help").stdout
    assert LEARNER in help_text
    out = tmp_path / "out"
    proc = localbalance(extended, "render", str(ROOT / "tests/data/cornell.xml"), "--out", str(out),
                        "--resolution", "8", "--spp", "16", "--learning", "global", "--iterations", "2",
                        "--learn-spp", "4", "--learner", LEARNER)
    assert proc.returncode == 0, proc.stderr[-2000:]
    stats = json.loads((out / "stats.json").read_text())
    assert stats["learner"] == LEARNER
    proc = snakemake(extended, "-n", "-p", "fig15", "--config", "budget=smoke")   # -p: the batches' series
    text = proc.stdout + proc.stderr
    comparison = yaml.safe_load((extended / "config/config.yaml").read_text())["budgets"]["smoke"]["learner_comparison"]
    for M in comparison["learn_spp"]:
        assert f"s2-global-M{M}-{LEARNER}" in text and f'"learner":"{LEARNER}"' in text, \
            f"M = {M}: the learner's series is not planned"   # a batch's series: its RenderSpec's JSON


def test_a_made_up_stat_is_written_under_its_name(extended, tmp_path):
    """A render's stats.json holds the stat under its name, and the copy's Stat names it.
    Caught: the checklist without its first step (no name in Stat: the render stops at
    Stat.MADE_UP)."""
    out = tmp_path / "out"
    proc = localbalance(extended, "render", str(ROOT / "tests/data/cornell.xml"), "--out", str(out),
                        "--resolution", "4", "--spp", "8")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert json.loads((out / "stats.json").read_text())[STAT_KEY] == 8.0
    env = {**os.environ, "PYTHONPATH": str(extended / "src")}
    names = subprocess.run([sys.executable, "-c", "from localbalance.vocabulary import STAT_KEYS; print(sorted(STAT_KEYS))"],
                           env=env, capture_output=True, text=True, timeout=120).stdout
    assert STAT_KEY in names


# --- a kind of figure ----------------------------------------------------------------------

KIND = "exposures"   # a kind made up here: each scene's exposure, as bars
KIND_MODULE = '''"""Each scene's exposure, as bars (made up by tests/workflow/test_extending.py)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

DRAWS = "each scene's exposure"
FILES = ("pdf", "png")


def plot(inputs, outputs, scenes: Sequence[str], exposure: Mapping[str, float]) -> None:
    """The bars of the configured scenes' exposures."""
    from .. import common

    common.save(figure(scenes, exposure), outputs["pdf"], outputs["png"])


def figure(scenes: Sequence[str], exposure: Mapping[str, float]):
    """One bar per scene."""
    from .. import common

    fig, ax = common.plt.subplots(figsize=(4, 3))
    ax.bar(list(scenes), [exposure[s] for s in scenes])
    ax.set_ylabel("exposure")
    return fig
'''
LAST_SHOW = '    "learners": Show("learners", "learners", False, _learners_figure),\n'
SHOWS_ENUM = "enum: [scenes, curves, colormap, renders, three_strategies, convergence, maps, decomposition, learners"


@pytest.mark.slow
def test_a_made_up_kind_of_figure_is_planned_and_drawn(tmp_path):
    """The figure-kind checklist in a copy of the workflow and the package: the kind's
    module, its caption, what a figure of it shows (catalogue.SHOWS and the schema's enum), and
    a figure of it in the configuration (fig99); the smoke pipeline plans that figure's plot
    alone, passes it the parameters it names, draws its PDF and PNG, and the report shows
    its PNG with the caption.
    Caught: the module left out of a hand-written registry (the plan refused the figure),
    before the registry was the folder's modules; the caption left out (the run draws the
    figure; the report stops at the missing workflow/report/exposures.rst); the schema's
    enum step left out (the DAG build stops: "'exposures' is not one of [...]")."""
    from PIL import Image

    wd = copy_workflow(tmp_path / "wf", copy_src=True)
    kinds = wd / "src/localbalance/figures/kinds"
    # 1. the module
    (kinds / f"{KIND}.py").write_text(KIND_MODULE, encoding="utf-8")
    # 2. its caption
    (wd / f"workflow/report/{KIND}.rst").write_text("Each scene's exposure (a kind made up by the tests).\n")
    # 3. what a figure of it shows: a Show of catalogue.SHOWS (its kind, its slug, and the
    # Figure it makes: here one of every scene that measures no render), and the schema's enum
    edit(wd / "src/localbalance/pipeline/catalogue.py", LAST_SHOW,
         LAST_SHOW + f'    "{KIND}": Show("{KIND}", "{KIND}", False, _of_every_scene),\n')
    edit(wd / "workflow/schemas/config.schema.yaml", SHOWS_ENUM, SHOWS_ENUM + f", {KIND}")
    # 4. a figure of it in the configuration
    config_path = wd / "config" / "config.yaml"
    config = yaml.safe_load(config_path.read_text())
    config["figures"]["fig99"] = {"shows": KIND}
    config_path.write_text(yaml.safe_dump(config, sort_keys=False))
    jobs = planned(snakemake(wd, "-n", "fig99", "--config", "budget=smoke"))
    assert jobs == {f"plot_{KIND}": 1, "fig99": 1}, jobs
    proc = snakemake(wd, "fig99", "--cores", "1", "--config", "budget=smoke")
    assert "Plot fig99: each scene's exposure" in proc.stdout + proc.stderr
    figures = wd / "figures/smoke"
    assert (figures / f"fig99_{KIND}.pdf").read_bytes()[:5] == b"%PDF-"
    with Image.open(figures / f"fig99_{KIND}.png") as im:
        assert im.format == "PNG" and min(im.size) > 100
    # the report, whose rule outputs carry the kind's caption (its front page includes the
    # claims' table, which this test does not make: a placeholder)
    (figures / "claims.rst").write_text("(no claims: tests/workflow/test_extending.py)\n")
    snakemake(wd, "fig99", "--report", str(tmp_path / "report.html"), "--config", "budget=smoke")
    assert "<p>Each scene's exposure (a kind made up by the tests).</p>" in (tmp_path / "report.html").read_text()
