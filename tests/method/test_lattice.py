"""The lattice (``--stride S``): the film keeps its resolution, only the pixel at offset
(⌊S/2⌋, ⌊S/2⌋) of each S×S block is rendered and measured, each over its own film pixel.

Per-pixel comparisons with Mitsuba's own ``path`` (run by ``mi.render``, box filter) use
the Welch test of test_against_path.py (standard errors from independent replicate renders of
each side, Bonferroni over the pixels).
"""

import json
import subprocess
import sys

import mitsuba as mi
import numpy as np
import pytest

from conftest import CORNELL, load_cornell, sky_scene, thin_lens_scene
from localbalance import cli
from localbalance.method import run as render
from reference import Z, compare, from_replicates

FILM, STRIDE = 32, 4                 # a 32² film, its 8² lattice
LATTICE = FILM // STRIDE
DEPTH = 6
R, SPP = 32, 128                     # replicates of the lattice renders: 4096 samples per pixel
R_PATH, SPP_PATH = 16, 2048          # mi.render(path) of the whole film: 32768 samples per pixel


def at_lattice(image, stride=STRIDE):
    """The film image's pixels of the lattice: offset ⌊S/2⌋ in each S×S block."""
    return image[stride // 2::stride, stride // 2::stride]


@pytest.mark.slow
def test_lattice_renders_match_mitsuba_path_at_the_lattice_pixels():
    """A thin-lens scene (box filter), 32² film at stride 4: the 8² lattice of our integrator
    (α = 0.5, max_depth 6) and of ``groundtruth`` (Mitsuba's path through our lattice camera)
    against mi.render(path) of the whole film read at the lattice pixels, pixel by pixel
    (Bonferroni over both sides' 64 pixels). This pins the lattice camera to Mitsuba's.

    Power (asserted): each resolves a bias of 35 % of the value at the median pixel (it
    measured 9 % for ours, 3 % for groundtruth).
    Caught, by our side's worst pixel: the lattice offset 0 instead of ⌊S/2⌋ (|t| 35 times its
    bound); the camera sample jittered over the S×S block instead of its film pixel (5.5
    times); the aperture sample at the lens centre (5.5 times)."""
    scene = thin_lens_scene(FILM)
    assert scene.sensors()[0].needs_aperture_sample()
    path = mi.load_dict({"type": "path", "max_depth": DEPTH})
    reference = from_replicates([at_lattice(mi.render(scene, integrator=path, spp=SPP_PATH, seed=7000 + r).numpy())
                                 for r in range(R_PATH)])
    ours = from_replicates([render.run(scene, render.Configuration(spp=SPP, max_depth=DEPTH, seed=7100 + r,
                                                                   stride=STRIDE), progress=False).image
                            for r in range(R)])
    truth = from_replicates([render.groundtruth(scene, SPP, DEPTH, seed=7200 + r, progress=False,
                                                stride=STRIDE).image for r in range(R)])
    tests = 2 * LATTICE ** 2
    for label, side in (("ours", ours), ("groundtruth", truth)):
        c = compare(side, reference, tests)
        worst = int(np.argmin(c.tail))
        print(label, f"max |t|/bound {abs(c.t[worst]) / c.bound[worst]:.2f}, "
                     f"median resolvable {np.median(c.resolvable()):.3f}")
        assert c.passes(), (f"{label}: lattice pixel {divmod(worst, LATTICE)}: {side.mean[worst]:.5f} vs path "
                            f"{reference.mean[worst]:.5f} (t = {c.t[worst]:.2f}, bound {c.bound[worst]:.2f})")
        assert np.median(c.resolvable()) < 0.35, f"{label} resolves {np.median(c.resolvable()):.3f} at the median"


def test_lattice_mean_variance_estimates_the_films():
    """The lattice is a systematic sample of the film's pixels, one per block: its mean V
    (eq. 2's and the image's) estimates the whole film's. Spheres under a sky (light from
    every direction, so V varies smoothly over the image), a 128² film at stride 4 (a 32²
    lattice) against the full 128² film, 256 samples per pixel: the difference is within Z
    of its standard error, taken from the per-pixel spread of each side's V (the lattice's
    as a sample of 1024 of the film's 16384 pixels, without replacement, plus the film's).

    Power (asserted): a difference of 10 % of either V. An offset or a jitter over the
    block would still sample the film's pixels evenly: the per-pixel test above catches those.
    Caught: the lattice's rows not strided (row + ⌊S/2⌋ for row·S + ⌊S/2⌋: the top quarter of
    the film; z = −20 for both V)."""
    scene = sky_scene(128)
    full = render.run(scene, render.Configuration(spp=256, seed=31), progress=False)
    lattice = render.run(scene, render.Configuration(spp=256, seed=32, stride=4), progress=False)
    assert lattice.image.shape == (32, 32, 3) and lattice.stats["film_resolution"] == [128, 128]
    for name in ("variance", "variance_image"):
        a, b = getattr(lattice, name).ravel(), getattr(full, name).ravel()
        se = np.hypot(a.std(ddof=1) / np.sqrt(a.size) * np.sqrt(1 - a.size / b.size),
                      b.std(ddof=1) / np.sqrt(b.size))
        assert abs(a.mean() - b.mean()) < Z * se, f"{name}: lattice {a.mean():.5g} vs film {b.mean():.5g} (SE {se:.2g})"
        assert Z * se < 0.10 * b.mean(), f"{name}: SE {se:.2g} does not resolve 10 %"
        assert a.mean() == pytest.approx(lattice.stats[name]) and b.mean() == pytest.approx(full.stats[name])


def test_bad_strides_are_refused_by_the_library():
    """0, negative, or not a divisor of the film's width and height: ConfigError("stride")."""
    scene = load_cornell(12)
    for stride in (0, -2):
        with pytest.raises(render.ConfigError, match="stride: must be a positive integer") as e:
            render.Configuration(stride=stride).validate()
        assert e.value.parameter == "stride"
    for stride in (5, 24):
        with pytest.raises(render.ConfigError, match=r"stride: must divide the film's width and height \(12x12\)"):
            render.run(scene, render.Configuration(spp=4, stride=stride), progress=False)
        with pytest.raises(render.ConfigError, match="stride: must divide"):
            render.groundtruth(scene, 4, 2, stride=stride, progress=False)


@pytest.mark.parametrize("command", ["render", "groundtruth"])
@pytest.mark.parametrize("stride,needle", [("0", "positive integer"), ("-4", "positive integer"),
                                           ("3", "must divide the film's width and height (12x8)"),
                                           ("8", "must divide")])
def test_bad_strides_one_line_exit_2_nothing_written(tmp_path, capsys, command, stride, needle):
    out = tmp_path / "out"
    code = cli.main([command, CORNELL, "--out", str(out), "--resolution", "12x8", "--spp", "4",
                     "--stride", stride])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "--stride" in err and needle in err, err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_cli_lattice_outputs_and_stats(tmp_path):
    """``--resolution 16 --stride 4``: every output 4², stats with the film and the stride."""
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "localbalance", "render", CORNELL, "--out", str(out),
                           "--resolution", "16", "--stride", "4", "--spp", "8", "--learning", "global",
                           "--iterations", "1", "--learn-spp", "4"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    stats = json.loads((out / "stats.json").read_text())
    assert stats["resolution"] == [4, 4] and stats["film_resolution"] == [16, 16] and stats["stride"] == 4
    assert np.load(out / "weights_history.npz")["weights"].shape == (2, 4, 4, 2)
    assert stats["reconstruction_filter"] == "BoxFilter" and "warning" not in proc.stderr


def test_a_reconstruction_filter_other_than_box_is_named_on_stderr(capsys):
    """The per-pixel estimates are box-filter means: a gaussian film filter is warned about
    in one line, and recorded in the stats."""
    result = render.run(thin_lens_scene(8, "gaussian"), render.Configuration(spp=4), progress=False)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "GaussianFilter" in err[0] and "warning" in err[0], err
    assert result.stats["reconstruction_filter"] == "GaussianFilter"
    render.run(thin_lens_scene(8), render.Configuration(spp=4), progress=False)
    assert capsys.readouterr().err == ""
