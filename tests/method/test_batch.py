"""`localbalance batch`: several series of one scene and seed in one process write exactly
the folders that separate `localbalance render` runs write (but their clocks), all of
them or none, and bad input stops it before anything renders."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from localbalance.files import outputs
from localbalance.render_spec import RenderSpec
from localbalance.vocabulary import Stat

ROOT = Path(__file__).resolve().parents[2]
SCENE = str(ROOT / "tests/data/cornell.xml")
# stats that are clocks (or follow from them): the only ones a batch may change
CLOCKS = {Stat.JOB_CLOCK, Stat.T_LEARN, Stat.T_LEARN_ITERATIONS, Stat.T_RENDER, Stat.T_COMPILE,
          Stat.EFFICIENCY_JOB_CLOCK, Stat.EFFICIENCY_IMAGE_JOB_CLOCK, "samples_per_second"}
SERIES = {  # --out -> what the series renders
    "learned/K{K}": RenderSpec(learning="global", iterations=(1, 2), learn_spp=4, spp=16, resolution=(8, 8),
                               learner="grid-reuse"),
    "reference": RenderSpec(spp=16, resolution=(8, 8)),
    "other-film/K{K}": RenderSpec(learning="direct", iterations=(1,), learn_spp=4, spp=12, resolution=(12, 12)),
}
FOLDERS = ("learned/K1", "learned/K2", "reference", "other-film/K1")


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "localbalance", *args], capture_output=True, text=True,
                          timeout=600, cwd=ROOT)


def batch(out: Path, series: dict[str, RenderSpec | str], *extra: str) -> subprocess.CompletedProcess:
    """`localbalance batch` of ``series`` (a spec, or the JSON text given as it is)."""
    args = [a for folder, spec in series.items()
            for a in ("--series", str(out / folder), spec if isinstance(spec, str) else spec.to_json())]
    return cli("batch", SCENE, *args, "--seed", "3", "--threads", "2", *extra)


def _same_folder(a: Path, b: Path) -> None:
    assert sorted(p.name for p in a.iterdir()) == sorted(p.name for p in b.iterdir())
    for name in (outputs.IMAGE, outputs.VARIANCE, outputs.WEIGHTS):
        if (a / name).exists():
            assert (a / name).read_bytes() == (b / name).read_bytes(), (a, name)
    if (a / outputs.HISTORY).exists():
        with np.load(a / outputs.HISTORY) as x, np.load(b / outputs.HISTORY) as y:
            assert sorted(x.files) == sorted(y.files)
            for key in x.files:
                np.testing.assert_array_equal(x[key], y[key])
    sa, sb = (json.loads((f / outputs.STATS).read_text()) for f in (a, b))
    assert sa.keys() == sb.keys()
    assert {k: v for k, v in sa.items() if k not in CLOCKS} == {k: v for k, v in sb.items() if k not in CLOCKS}


@pytest.mark.slow
def test_batch_writes_what_separate_renders_write(tmp_path):
    """Two films, a learner and a reference in one process, against one process each.
    Caught: the batch's series sharing one scene loaded at the first series' film (the
    12x12 series then rendered 8x8)."""
    proc = batch(tmp_path / "batch", SERIES)
    assert proc.returncode == 0, proc.stderr
    for folder, spec in SERIES.items():
        proc = cli("render", SCENE, "--out", str(tmp_path / "alone" / folder), *spec.argv(),
                   "--seed", "3", "--threads", "2")
        assert proc.returncode == 0, proc.stderr
    for folder in FOLDERS:
        _same_folder(tmp_path / "batch" / folder, tmp_path / "alone" / folder)


REFERENCE = RenderSpec(spp=16)
BAD = {  # series -> what the one-line error names
    "a batch option in a series": ({"a": '{"spp": 16, "seed": 2}'}, "--series 1 (", "unknown keys ['seed']"),
    "a field of the wrong type": ({"a": '{"spp": "16"}'}, "--series 1 (", "spp: must be an integer"),
    "bad learn-spp": ({"a": REFERENCE, "b": RenderSpec(learning="global", iterations=(1,), learn_spp=3, spp=16)},
                      "--series 2 (", "--learn-spp: must be a non-negative even number"),
    "M*K above N": ({"a": REFERENCE, "b/K{K}": RenderSpec(learning="global", iterations=(1, 8), learn_spp=4, spp=16)},
                    "--series 2 (", "--spp: the total budget"),
    "not JSON": ({"a": "--learning none"}, "--series 1 (", "SPEC: not JSON"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_series_stop_the_batch_before_anything_renders(tmp_path, case):
    """One line naming the series and what is wrong, exit 2, nothing written (a bad second
    series stops the first too). Caught: a series' seed accepted (the batch's seeds then
    differ from the folders' names)."""
    series, where, what = BAD[case]
    proc = batch(tmp_path / "out", series)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and where in lines[0] and what in lines[0], proc.stderr
    assert not (tmp_path / "out").exists()


def test_one_thread_batch_loads_every_film_of_a_scene_with_an_environment_map(tmp_path):
    """The statue (an EXR sky) at two films with --threads 1: Mitsuba deadlocks loading an
    EXR on one thread, so the batch loads every film before it sets the thread count (the
    pipeline's render_threads 1). Caught: the thread count set after the first
    film's load (the second load hung: the timeout)."""
    statue = str(ROOT / "scenes/statue/scene.xml")
    args = [a for folder, res in (("f8", 8), ("f16", 16)) for a in
            ("--series", str(tmp_path / folder), RenderSpec(spp=4, resolution=(res, res), stride=res // 8).to_json())]
    proc = subprocess.run([sys.executable, "-m", "localbalance", "batch", statue, *args, "--threads", "1"],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert all((tmp_path / folder / outputs.STATS).is_file() for folder in ("f8", "f16"))
