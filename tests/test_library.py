"""The package as a library: what ``import localbalance`` sets up, scene loading for any
Mitsuba 3 scene (the film resized without $resx/$resy), and the render progress report."""

import fcntl
import json
import os
import re
import select
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

import mitsuba as mi
import numpy as np
import pytest

from conftest import write_envmap
from localbalance.files.scenes import SceneLoadError, load_scene
from localbalance.files.exr import read_rgb
from localbalance.method.progress import Progress

SRC = Path(__file__).parents[1] / "src"

FILM = '<film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/>{}</film>'
SCENE = """<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        {film}
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"/></shape>
    <shape type="rectangle">
        <transform name="to_world"><translate z="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="4, 4, 4"/></emitter>
    </shape>
    <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
</scene>
"""


def write_scene(folder: Path, film: str = FILM.format(""), name: str = "scene.xml") -> Path:
    """The scene, with the environment map it names (a relative path: found beside the file)."""
    write_envmap(str(folder / "sky.exr"), width=16, height=8)
    path = folder / name
    path.write_text(SCENE.format(film=film))
    return path


def python(code_or_args, env_drop=("DRJIT_LIBLLVM_PATH",)):
    """Run this interpreter on the source tree, without the variables in ``env_drop``."""
    env = {k: v for k, v in os.environ.items() if k not in env_drop}
    env["PYTHONPATH"] = str(SRC)
    args = ["-c", code_or_args] if isinstance(code_or_args, str) else code_or_args
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, timeout=300)


# --- import localbalance --------------------------------------------------------------------------

NOTEBOOK = """
import json, os
import localbalance
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
scene = mi.cornell_box()
scene["sensor"]["film"].update(width=8, height=6)
integrator = mi.load_dict({"type": "localbalance"})
image = mi.render(mi.load_dict(scene), integrator=integrator, spp=4)
print(json.dumps({"llvm": os.environ.get("DRJIT_LIBLLVM_PATH"), "integrator": type(integrator).__name__,
                  "shape": list(image.shape), "mean": float(mi.Float(image.array).numpy().mean())}))
"""


def test_import_sets_up_the_cpu_backend_and_registers_the_integrator():
    # Without DRJIT_LIBLLVM_PATH, Debian 12's libLLVM 15 aborts drjit on the first kernel.
    proc = python(NOTEBOOK)
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["llvm"] and os.path.isfile(out["llvm"])
    assert out["integrator"] == "LocalBalanceIntegrator" and out["shape"] == [6, 8, 3]
    assert np.isfinite(out["mean"]) and out["mean"] > 0.01


def test_import_after_drjit_fails_with_the_fix():
    """drjit loaded first, without DRJIT_LIBLLVM_PATH, may have picked Debian's crashing libLLVM:
    the import fails, naming the fix (it used to warn and go on)."""
    proc = python("import drjit\nimport localbalance")
    assert proc.returncode != 0
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("localbalance.backend.BackendError: drjit was imported before localbalance")
    assert "import localbalance before drjit" in last and "DRJIT_LIBLLVM_PATH=/" in last


# --- scene loading ----------------------------------------------------------------------------------

@pytest.mark.parametrize("film", [
    FILM.format(""),                                                            # no $resx/$resy
    '<film type="hdrfilm"><integer name="width" value="$resx"/><integer name="height" value="$resy"/></film>',
    FILM.format('<integer name="crop_width" value="9"/><integer name="crop_offset_x" value="3"/>'),
    "",                                                                         # Mitsuba's default film
], ids=["plain", "resx-without-default", "cropped", "no-film"])
def test_resolution_resizes_any_film(tmp_path, film):
    scene = load_scene(str(write_scene(tmp_path, film)), (12, 8))
    film = scene.sensors()[0].film()
    assert list(film.size()) == list(film.crop_size()) == [12, 8] and list(film.crop_offset()) == [0, 0]
    image = mi.render(scene, integrator=mi.load_dict({"type": "path"}), spp=4)
    assert image.shape == (8, 12, 3)


def test_without_resolution_the_file_decides(tmp_path):
    assert list(load_scene(str(write_scene(tmp_path)), None).sensors()[0].film().crop_size()) == [32, 32]


def test_cli_renders_a_scene_without_resx_at_the_resolution(tmp_path):
    scene = write_scene(tmp_path)
    out = tmp_path / "out"
    proc = python(["-m", "localbalance", "render", str(scene), "--out", str(out),
                   "--resolution", "12x8", "--spp", "4"], env_drop=())   # run from the checkout, not tmp_path
    assert proc.returncode == 0, proc.stderr[-2000:]
    image = read_rgb(out / "image.exr")
    assert image.shape == (8, 12, 3) and np.all(np.isfinite(image)) and image.mean() > 0


def test_a_broken_scene_is_one_line_with_mitsubas_whole_message(tmp_path):
    # Two unknown properties: Mitsuba's message lists them on lines of their own.
    scene = write_scene(tmp_path, name="broken.xml")
    bogus = '<float name="bogus" value="1"/><float name="bogus2" value="2"/>'
    scene.write_text(scene.read_text().replace('<shape type="sphere">', '<shape type="sphere">' + bogus))
    out = tmp_path / "out"
    proc = python(["-m", "localbalance", "render", str(scene), "--out", str(out), "--resolution", "8", "--spp", "4"],
                  env_drop=())
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert str(scene) in lines[0] and "unreferenced properties" in lines[0] and '"bogus2"' in lines[0]
    assert not out.exists()
    with pytest.raises(SceneLoadError, match="must be a <scene> with a sensor"):
        bsdf = tmp_path / "bsdf.xml"
        bsdf.write_text('<bsdf version="3.0.0" type="diffuse"/>')
        load_scene(str(bsdf), None)


# --- progress ---------------------------------------------------------------------------------------

def test_progress_in_a_log_file_writes_a_line_at_most_every_interval(tmp_path):
    log = tmp_path / "render.log"
    with open(log, "w") as stream, Progress(1000, stream=stream, interval=0.5) as progress:
        for _ in range(3):
            progress.update(100)     # well within the interval: no line yet
        assert log.read_text() == ""
        time.sleep(0.6)
        progress.update(200)         # 500 of 1000 after ~0.6 s
        progress.update(100)         # again within the interval
    lines = log.read_text().splitlines()
    assert len(lines) == 2, lines
    match = re.fullmatch(r"50\.0% of 1\.00k samples, ([\d.]+)(k?) samples/s, (\d\d:\d\d) left", lines[0])
    assert match, lines[0]
    rate = float(match.group(1)) * (1000 if match.group(2) else 1)
    assert 500 / 5 < rate <= 500 / 0.6 and match.group(3) in ("00:00", "00:01")
    assert re.fullmatch(r"done: 600 of 1\.00k samples \(60\.0%\) in 00:0\d, [\d.]+k? samples/s", lines[1]), lines[1]


def test_progress_on_a_terminal_draws_a_tqdm_bar():
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))   # a 100-column terminal
    with os.fdopen(slave, "w") as stream:
        assert stream.isatty()
        with Progress(2_000_000, stream=stream, interval=0.0) as progress:
            progress.update(1_000_000)
            progress.update(1_000_000)
    drawn = b""
    while select.select([master], [], [], 0.5)[0]:
        try:
            chunk = os.read(master, 65536)
        except OSError:   # the terminal's other end is closed
            break
        if not chunk:
            break
        drawn += chunk
    os.close(master)
    text = drawn.decode()
    assert "\r" in text and "100%" in text and "2.00M/2.00M" in text and "samples/s" in text, text
    assert "done:" not in text


def test_progress_needs_a_total():
    with pytest.raises(ValueError, match="total_samples must be positive"):
        Progress(0)
