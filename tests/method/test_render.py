"""One configuration end to end: variance estimate, determinism, outputs, bad input, backend."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import CORNELL, load_cornell
from localbalance import backend
from localbalance import cli
from localbalance.files import exr
from localbalance.measure import metrics
from localbalance.files import outputs
from localbalance.method import run as render

Z = 4.0


def test_variance_estimate_matches_spread_of_independent_renders():
    """Per pixel, N × (variance of R independent N-sample means) is what the two variances give
    for a mean of pairs sharing camera rays (metrics.variance_of_mean): the standard error that
    validation uses."""
    scene = load_cornell(16)
    N, R = 64, 24
    results = [render.run(scene, render.Configuration(spp=N, seed=s), progress=False) for s in range(R)]
    Y = np.stack([metrics.luminance(r.image) for r in results])   # (R, H, W)
    spread = N * Y.var(axis=0, ddof=1)
    estimate = np.mean([metrics.variance_of_mean(r.variance, r.variance_image) for r in results], axis=0)
    lit = estimate > 0
    ratio = spread[lit] / estimate[lit]
    se = ratio.std(ddof=1) / np.sqrt(ratio.size)
    assert abs(ratio.mean() - 1) < Z * se, f"spread/estimate = {ratio.mean():.3f} ± {se:.3f}"


def test_same_seed_same_image_different_seed_different():
    scene = load_cornell(16)
    config = render.Configuration(learning="global", iterations=2, learn_spp=8, spp=64, seed=5)
    a = render.run(scene, config, progress=False)
    b = render.run(scene, config, progress=False)
    c = render.run(scene, render.Configuration(learning="global", iterations=2, learn_spp=8, spp=64, seed=6),
                   progress=False)
    assert np.array_equal(a.image, b.image) and np.array_equal(a.weights, b.weights)
    assert np.array_equal(a.variance, b.variance)
    assert not np.array_equal(a.image, c.image)


def test_a_series_renders_each_k_as_a_run_of_that_k_alone():
    """run_series learns once and renders after each K: the result of K is bit for bit the one of
    a run with that K alone (its own seeds), and its learning time grows with K."""
    scene = load_cornell(16)
    config = render.Configuration(learning="global", iterations=4, learn_spp=8, spp=64, seed=9)
    series = render.run_series(scene, config, [1, 2, 4], progress=False)
    for result, k in zip(series, (1, 2, 4)):
        alone = render.run(scene, render.Configuration(learning="global", iterations=k, learn_spp=8,
                                                       spp=64, seed=9), progress=False)
        assert result.stats["iterations"] == k
        assert np.array_equal(result.image, alone.image) and np.array_equal(result.weights, alone.weights)
        assert np.array_equal(result.variance, alone.variance)
        assert np.array_equal(result.variance_image, alone.variance_image)
    assert series[0].stats["time_learn_s"] < series[2].stats["time_learn_s"]


def test_memory_bounded_passes_give_the_same_estimate():
    """Splitting the wavefront into passes changes the random numbers, not the expectation."""
    scene = load_cornell(16)
    whole = render.run(scene, render.Configuration(spp=512, seed=1), progress=False).stats
    split = render.run(scene, render.Configuration(spp=512, seed=2, max_wavefront=16 * 16 * 37),
                       progress=False).stats
    z = (whole["mean_luminance"] - split["mean_luminance"]) / np.hypot(whole["standard_error"], split["standard_error"])
    assert abs(z) < Z


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "localbalance.cli", *args], capture_output=True, text=True)


def test_cli_writes_every_output(tmp_path):
    out = tmp_path / "run"
    proc = run_cli("render", CORNELL, "--out", str(out), "--learning", "global", "--iterations", "2",
                   "--learn-spp", "8", "--spp", "32", "--resolution", "12x8", "--seed", "3", "--threads", "2")
    assert proc.returncode == 0, proc.stderr
    assert sorted(os.listdir(out)) == ["image.exr", "stats.json", "variance.exr", "weights.exr",
                                      "weights_history.npz"]
    assert exr.read_rgb(out / "image.exr").shape == (8, 12, 3)
    assert sorted(exr.read_exr(out / "variance.exr")) == ["Y", "image", "render"]   # render: the final render's
    assert sorted(exr.read_exr(out / "weights.exr")) == ["brdf", "light"]
    history = np.load(out / "weights_history.npz")
    assert history["weights"].shape == (3, 8, 12, 2)
    stats = json.loads((out / "stats.json").read_text())
    for key in ("variance", "variance_image", "efficiency_image_job_clock", "efficiency_image_per_sample",
                "job_wall_clock_s", "time_learn_s", "time_render_s", "efficiency_job_clock", "efficiency_per_sample",
                "rays_per_sample", "rays_per_sample_by_type", "film_resolution", "stride",
                "spp", "learn_spp", "iterations", "learning", "strategies", "alpha0", "max_depth", "resolution",
                "samples_per_second", "invalid_samples", "variant", "seed", "mitsuba", "drjit"):
        assert key in stats, key
    assert stats["resolution"] == [12, 8] and stats["spp"] == 32 and stats["variant"] == "llvm_ad_rgb"
    assert stats["pixel_jitter"] is True
    assert stats["efficiency_job_clock"] == pytest.approx(1 / (stats["variance"] * stats["job_wall_clock_s"]))
    assert stats["efficiency_per_sample"] == pytest.approx(1 / (stats["variance"] * 32))
    assert stats["efficiency_image_job_clock"] == pytest.approx(1 / (stats["variance_image"] * stats["job_wall_clock_s"]))
    assert stats["efficiency_image_per_sample"] == pytest.approx(1 / (stats["variance_image"] * 32))
    assert not [n for n in os.listdir(tmp_path) if "partial" in n]


def test_cli_renders_several_k_from_one_learning_run_and_pixel_centres(tmp_path):
    proc = run_cli("render", CORNELL, "--out", str(tmp_path / "K{K}"), "--learning", "global", "--iterations",
                   "1,2", "--learn-spp", "8", "--spp", "32", "--resolution", "8", "--pixel-centres")
    assert proc.returncode == 0, proc.stderr
    stats = {k: json.loads((tmp_path / f"K{k}" / "stats.json").read_text()) for k in (1, 2)}
    assert [stats[k]["iterations"] for k in (1, 2)] == [1, 2] and stats[1]["pixel_jitter"] is False
    proc = run_cli("render", CORNELL, "--out", str(tmp_path / "one"), "--learning", "global", "--iterations",
                   "1,2", "--learn-spp", "8", "--spp", "32")
    assert proc.returncode == 2 and "--out" in proc.stderr and "{K}" in proc.stderr
    assert not (tmp_path / "one").exists()


def test_groundtruth_cli(tmp_path):
    proc = run_cli("groundtruth", CORNELL, "--out", str(tmp_path / "gt"), "--spp", "16", "--max-depth", "2")
    assert proc.returncode == 0, proc.stderr
    assert sorted(os.listdir(tmp_path / "gt")) == ["image.exr", "stats.json", "variance.exr"]


BAD = [
    (["--alpha0", "0.95"], "--alpha0"),
    (["--alpha0", "0.05"], "--alpha0"),
    (["--strategies", "3", "--weights0", "0.5,0.3,0.3"], "sum to 1"),
    (["--strategies", "3", "--weights0", "0.05,0.5,0.45"], "--weights0"),
    (["--spp", "0"], "--spp"),
    (["--spp", "-4"], "--spp"),
    (["--resolution", "0"], "--resolution"),
    (["--resolution", "16xq"], "--resolution"),
    (["--learning", "global", "--iterations", "4", "--learn-spp", "16", "--spp", "32"], "--spp"),
    (["--strategies", "4"], "--strategies"),
    (["--learning", "local"], "--learning"),
    (["--learning", "global", "--iterations", "4", "--learn-spp", "16", "--spp", "64",
      "--exclude-learning-samples"], "--spp"),
]


@pytest.mark.parametrize("args,needle", BAD)
def test_bad_input_one_line_exit_2_nothing_written(tmp_path, capsys, args, needle):
    out = tmp_path / "out"
    assert cli.main(["render", CORNELL, "--out", str(out), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not out.exists()


def test_bad_scene(tmp_path, capsys):
    broken = tmp_path / "broken.xml"
    broken.write_text("<scene version='3.0.0'><shape type='nonsense'/></scene>")
    for path, needle in ((str(tmp_path / "missing.xml"), "no such file"), (str(broken), "cannot load")):
        assert cli.main(["render", path, "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and needle in err, err
    assert not (tmp_path / "out").exists()


def test_console_script_reports_without_traceback(tmp_path):
    proc = run_cli("render", CORNELL, "--out", str(tmp_path / "o"), "--alpha0", "2")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and "--alpha0" in proc.stderr


def test_interrupted_write_leaves_nothing(tmp_path, monkeypatch):
    result = render.run(load_cornell(8), render.Configuration(spp=4), progress=False)

    def fail(*_, **__):
        raise OSError("disk full")

    monkeypatch.setattr(outputs.np, "savez_compressed", fail)
    with pytest.raises(OSError):
        outputs.write([result], [str(tmp_path / "run")])
    assert os.listdir(tmp_path) == []


def small_result(value: float, strategies=("light", "brdf")) -> outputs.Result:
    """A 2×3 render folder's worth of arrays, every value ``value``."""
    S = len(strategies)
    return outputs.Result(np.full((2, 3, 3), value), np.full((2, 3), value), np.full((2, 3), value),
                          np.full((2, 3, S), 1 / S), np.full((1, 2, 3, S), 1 / S), strategies,
                          {"spp": 4, "spp_image": 4, "value": value})


def test_write_places_all_folders_or_none(tmp_path, monkeypatch):
    """Two folders, the second one's rename into place failing: neither appears, the earlier
    render that the first replaced is back as it was, the parent folders the call created
    are gone, and nothing temporary is left; without the failure both appear, the earlier
    render replaced.

    Caught: the former per-file moves (when the second folder failed, the first held the new
    render and the second's parent folder stayed), and a rollback that did not put the
    earlier render back."""
    earlier, series = tmp_path / "earlier", tmp_path / "new" / "series"
    outputs.write([small_result(1.0)], [str(earlier)])
    before = {p.name: p.read_bytes() for p in earlier.iterdir()}
    targets = [str(earlier), str(series / "K2")]
    moves = {name: getattr(os, name) for name in ("rename", "replace")}

    def failing(move):
        def fail_into_k2(src, dst):
            if "K2" in Path(dst).parts:
                raise OSError("disk full")
            move(src, dst)
        return fail_into_k2

    for name, move in moves.items():   # any move into the second folder fails
        monkeypatch.setattr(outputs.os, name, failing(move))
    with pytest.raises(OSError, match="disk full"):
        outputs.write([small_result(2.0), small_result(3.0)], targets)
    assert sorted(os.listdir(tmp_path)) == ["earlier"], os.listdir(tmp_path)
    assert {p.name: p.read_bytes() for p in earlier.iterdir()} == before
    monkeypatch.undo()
    outputs.write([small_result(2.0), small_result(3.0)], targets)
    assert [outputs.RenderFolder(Path(t)).stats["value"] for t in targets] == [2.0, 3.0]
    assert sorted(os.listdir(tmp_path)) == ["earlier", "new"] and os.listdir(series) == ["K2"]


def test_write_refuses_a_folder_holding_other_files(tmp_path, capsys):
    """A folder that holds anything but a render is never replaced: write raises naming it,
    and the CLI stops with status 2 and one line before it renders.

    Caught: write without check_targets (it replaced the folder, the user's notes.txt with
    it, as ``--out .`` would have replaced the working folder)."""
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("keep")
    with pytest.raises(ValueError, match="notes.txt"):
        outputs.write([small_result(1.0)], [str(folder)])
    assert cli.main(["render", CORNELL, "--out", str(folder), "--spp", "4"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--out" in err and "notes.txt" in err, err
    assert os.listdir(folder) == ["notes.txt"] and sorted(os.listdir(tmp_path)) == ["mine"]


def test_weights_with_unknown_channels_are_an_error(tmp_path):
    """weights.exr must hold the channels of 2 or 3 strategies exactly.

    Caught: the former reader, which dropped a channel it did not know ("guided" vanished
    and two weights summing to 2/3 were returned)."""
    outputs.write([small_result(1.0, ("light", "brdf", "uniform"))], [str(tmp_path / "run")])
    assert outputs.RenderFolder(tmp_path / "run").weights.shape == (2, 3, 3)
    exr.write_exr(tmp_path / "run" / outputs.WEIGHTS, {c: np.full((2, 3), 1 / 3) for c in ("light", "brdf", "guided")})
    with pytest.raises(ValueError, match="guided.*allowed: light, brdf or light, brdf, uniform"):
        outputs.RenderFolder(tmp_path / "run").weights


def test_backend_respects_user_llvm_path_and_names_the_fix(monkeypatch):
    monkeypatch.setenv("DRJIT_LIBLLVM_PATH", "/somewhere/libLLVM.so")
    backend.configure_llvm()
    assert os.environ["DRJIT_LIBLLVM_PATH"] == "/somewhere/libLLVM.so"
    assert backend.find_libllvm() is not None, "the karellen-llvm-core wheel is a dependency"
    # the look-ups fail before the package is imported (it configures the backend on import)
    proc = subprocess.run([sys.executable, "-c", "import importlib.metadata as m, glob; m.files = lambda name: []; "
                           "glob.glob = lambda *_: []; import localbalance.backend as b; b.set_variant('llvm_ad_rgb')"],
                          capture_output=True, text=True, env={**os.environ, "DRJIT_LIBLLVM_PATH": ""})
    assert proc.returncode != 0 and "karellen-llvm-core" in proc.stderr and "libllvm19" in proc.stderr


def test_unknown_variant():
    with pytest.raises(backend.BackendError, match="--variant"):
        backend.set_variant("spectral_nonsense")


def test_passes_bound_the_wavefront():
    from localbalance.defaults import PAIR
    from localbalance.method.passes import pass_sizes
    for spp, P, bound in ((32768, 128 * 128, 1 << 22), (8, 100, 250), (6, 10**6, 1000), (10, 7, 40)):
        sizes = pass_sizes(spp, P, bound)
        assert sum(sizes) == spp
        assert all(s % PAIR == 0 for s in sizes)             # pairs never straddle two passes
        assert all(s * P <= max(bound, PAIR * P) for s in sizes)   # one pair per pixel at least
    with pytest.raises(ValueError, match="multiple of 2"):
        pass_sizes(7, 100, 250)


def test_one_thread_with_an_environment_map(tmp_path):
    """Mitsuba deadlocks loading an EXR with a one-thread pool; the CLI sets threads after loading."""
    statue = os.path.join(os.path.dirname(__file__), "..", "..", "scenes", "statue", "scene.xml")
    proc = subprocess.run([sys.executable, "-m", "localbalance.cli", "render", statue, "--out", str(tmp_path / "o"),
                           "--threads", "1", "--resolution", "8", "--spp", "4"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
