"""The package as a library: what ``import localbalance`` sets up, scene loading for any
Mitsuba 3 scene (the film resized without $resx/$resy), and the render progress report."""

import fcntl
import json
import os
import re
import select
import string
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
import json, os, sys
import localbalance
loaded = sorted({"mitsuba", "drjit"} & set(sys.modules))
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
scene = mi.cornell_box()
scene["sensor"]["film"].update(width=8, height=6)
integrator = mi.load_dict({"type": "localbalance"})
image = mi.render(mi.load_dict(scene), integrator=integrator, spp=4)
print(json.dumps({"loaded": loaded, "llvm": os.environ.get("DRJIT_LIBLLVM_PATH"),
                  "integrator": type(integrator).__name__,
                  "shape": list(image.shape), "mean": float(mi.Float(image.array).numpy().mean())}))
"""


def test_import_loads_neither_mitsuba_nor_drjit_then_a_variant_renders_with_the_integrator():
    """``import localbalance`` loads neither Mitsuba nor Dr.Jit (the DAG build and the plot
    jobs stay light) but sets up the CPU backend, and once a JIT variant is set the
    integrator is registered and renders. Without DRJIT_LIBLLVM_PATH, Debian 12's libLLVM 15
    aborts drjit on the first kernel.

    Caught: an ``import mitsuba`` at the end of the package's __init__ (drjit and mitsuba
    loaded by the import)."""
    proc = python(NOTEBOOK)
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["loaded"] == [], f"import localbalance loaded {out['loaded']}"
    assert out["llvm"] and os.path.isfile(out["llvm"])
    assert out["integrator"] == "LocalBalanceIntegrator" and out["shape"] == [6, 8, 3]
    assert np.isfinite(out["mean"]) and out["mean"] > 0.01


def test_import_after_drjit_is_an_error_naming_the_fix():
    """drjit imported before localbalance could point it at a usable libLLVM: the import
    raises BackendError, whose message names the fix (the import order, or the variable).

    Caught: the former RuntimeWarning, after which the integrator rendered on whatever
    libLLVM drjit had found (Debian 12's 15 aborts on the first kernel)."""
    proc = python("import drjit\nimport localbalance\nprint('imported')")
    assert proc.returncode == 1 and "imported" not in proc.stdout, proc.stdout + proc.stderr[-2000:]
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("localbalance.backend.BackendError: "), proc.stderr[-2000:]
    assert "import localbalance before drjit" in last and "DRJIT_LIBLLVM_PATH=/" in last


REBIND = string.Template("""
import inspect, json, sys
import localbalance
from localbalance import backend
import mitsuba as mi
# llvm_ad_mono stands for a second JIT variant: the integrator's classes can be defined under
# it (the rebinding), though they render RGB only.
backend.JIT_VARIANTS = backend.JIT_VARIANTS + ("llvm_ad_mono",)
out = []
for variant in $variants:
    mi.set_variant(variant)
    from localbalance.method import run   # needs a variant; imported once
    classes = [cls for name in localbalance.MITSUBA_MODULES
               for cls in vars(sys.modules["localbalance." + name]).values()
               if inspect.isclass(cls) and cls.__module__ == "localbalance." + name]
    made = run.make_integrator(run.Configuration())
    loaded = mi.load_dict({"type": "localbalance"})
    step = {"variant": variant, "classes": len(classes),
            "derive": all(issubclass(cls, mi.Integrator) for cls in classes),
            "made": isinstance(made, mi.Integrator) and type(made) in classes,
            "loaded": type(loaded) in classes}
    if variant.endswith("_rgb"):
        scene = mi.load_dict({"type": "scene", "ball": {"type": "sphere", "center": [0, 0, 3]},
                              "sky": {"type": "constant"}, "sensor": {"type": "perspective",
                              "film": {"type": "hdrfilm", "width": $size, "height": $size}}})
        stats = run.run(scene, run.Configuration(spp=$spp, seed=len(out)), progress=False).stats
        step |= {"mean": stats["mean_luminance"], "se": stats["standard_error"]}
    out.append(step)
print(json.dumps(out))
""")


def rebind(variants, size=4, spp=4) -> list[dict]:
    """Run REBIND over ``variants`` in a fresh interpreter: what each switch left."""
    proc = python(REBIND.substitute(variants=repr(tuple(variants)), size=size, spp=spp), env_drop=())
    assert proc.returncode == 0, proc.stderr[-3000:]
    steps = json.loads(proc.stdout.strip().splitlines()[-1])
    for step in steps:
        assert step["classes"] >= 1 and step["derive"] and step["made"] and step["loaded"], step
    return steps


def test_a_variant_switch_rebinds_every_class_deriving_from_a_mitsuba_type():
    """After each switch (llvm_ad_rgb, a second JIT variant, back), every class of
    localbalance.MITSUBA_MODULES derives from the new variant's mi.Integrator, and
    run.make_integrator and mi.load_dict build the current class; back on llvm_ad_rgb it
    renders. (No second RGB JIT variant runs here without a GPU: llvm_ad_mono stands for one;
    test_cuda_variant_renders_after_a_switch switches to cuda_ad_rgb where one is usable.)

    Caught: integrator.py deriving from ``mitsuba.ad.integrators.common.ADIntegrator``, which
    Mitsuba does not reload on a switch (it reloads ``mitsuba.python.ad.integrators.common``):
    reloaded, the class still derived from the first variant's types ("derive" false); the
    variant callback without its reload (the integrator unknown under the second variant);
    and run.py holding the class it imported (``from .integrator import
    LocalBalanceIntegrator``: "made" false)."""
    steps = rebind(("llvm_ad_rgb", "llvm_ad_mono", "llvm_ad_rgb"))
    assert steps[-1]["mean"] > 0.1


def _cuda_usable() -> bool:
    import drjit as dr

    return dr.has_backend(dr.JitBackend.CUDA)


@pytest.mark.skipif(not _cuda_usable(), reason="no usable CUDA device: cuda_ad_rgb cannot run here")
def test_cuda_variant_renders_after_a_switch():
    """llvm_ad_rgb → cuda_ad_rgb → llvm_ad_rgb: the classes are rebound at each switch, and
    the two backends render the same image mean (within 4 combined standard errors)."""
    steps = rebind(("llvm_ad_rgb", "cuda_ad_rgb", "llvm_ad_rgb"), size=16, spp=1024)
    for other in steps[1:]:
        z = (other["mean"] - steps[0]["mean"]) / np.hypot(steps[0]["se"], other["se"])
        assert abs(z) < 4, f"{other['variant']} {other['mean']:.5f} vs llvm_ad_rgb {steps[0]['mean']:.5f} (z = {z:.2f})"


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
