"""Shared fixtures: the variant (``--variant``), the core tests' scenes (a Cornell box, an
environment-lit scene) and their reference, Mitsuba's path run by Mitsuba (tests/reference.py),
and the smoke run of the pipeline."""

import os

import numpy as np
import pytest

from localbalance import backend
from localbalance.files import exr  # first: importing localbalance sets up Dr.Jit's CPU backend

import mitsuba as mi


def pytest_addoption(parser):
    parser.addoption("--variant", default="llvm_ad_rgb", choices=backend.VARIANTS,
                     help="Mitsuba variant of the tests (default llvm_ad_rgb; cuda_ad_rgb on a GPU machine)")


def _threads() -> int:
    """Dr.Jit's threads in this process: the cores, shared among pytest-xdist's workers, but
    never one (Mitsuba 3.9 deadlocks loading an EXR on one thread, see backend.set_threads)."""
    return max(2, os.cpu_count() // int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")))


def pytest_configure(config):
    """Set the variant before collection: test modules import localbalance.method.integrator."""
    try:
        backend.set_variant(config.getoption("variant"), threads=_threads())
    except backend.BackendError as e:
        raise pytest.UsageError(str(e)) from None


# Under pytest-xdist (`make test` runs `pytest -n CORES --dist loadgroup`), the tests that
# use one of these session fixtures run on one worker, so that it is made once; every
# other test runs on the worker of its module, whose module fixtures are then made once.
SHARED_FIXTURES = ("smoke", "mitsuba_path")


def pytest_collection_modifyitems(config, items):
    for item in items:
        group = next((f for f in SHARED_FIXTURES if f in item.fixturenames), item.module.__name__)
        item.add_marker(pytest.mark.xdist_group(group))


DATA = os.path.join(os.path.dirname(__file__), "data")
CORNELL = os.path.join(DATA, "cornell.xml")


def load_cornell(size=16):
    return mi.load_file(CORNELL, resx=size, resy=size)


def write_envmap(path, width=64, height=32):
    """A sky gradient with a small sun ~10⁴ times brighter: high-frequency light."""
    v = (np.arange(height) + 0.5) / height
    u = (np.arange(width) + 0.5) / width
    sky = np.clip(1.2 - v, 0.1, None)[:, None] * np.ones((1, width))
    image = np.stack([0.4 * sky, 0.6 * sky, 1.0 * sky], axis=-1)
    sun = (np.abs(v[:, None] - 0.25) < 1.5 / height) & (np.abs(u[None, :] - 0.3) < 1.5 / width)
    image[sun] = 2000.0
    exr.write_rgb(path, image.astype(np.float32))


def envmap_scene(path, size=16):
    """Diffuse and rough-metal spheres on a diffuse ground under the environment map."""
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 40,
                   "to_world": mi.ScalarTransform4f().look_at([0, 1.2, 4], [0, 0.4, 0], [0, 1, 0]),
                   "sampler": {"type": "independent"},
                   "film": {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": "box"}}},
        "env": {"type": "envmap", "filename": path},
        "ground": {"type": "rectangle", "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90).scale(3),
                   "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}}},
        "ball": {"type": "sphere", "center": [-0.6, 0.5, 0], "radius": 0.5,
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.7, 0.3, 0.2]}}},
        "metal": {"type": "sphere", "center": [0.6, 0.5, 0], "radius": 0.5,
                  "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.15, "material": "Au"}},
    })


def sky_scene(size=16):
    """Diffuse and rough-metal spheres on a diffuse ground under a constant sky, filling the
    view: light comes from every direction, so the uniform strategy's density matters in
    every sample."""
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 40,
                   "to_world": mi.ScalarTransform4f().look_at([0, 3, 2.5], [0, 0.3, 0], [0, 1, 0]),
                   "sampler": {"type": "independent"},
                   "film": {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": "box"}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [1.0, 0.9, 0.8]}},
        "ground": {"type": "rectangle", "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90).scale(10),
                   "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}}},
        "ball": {"type": "sphere", "center": [-0.6, 0.5, 0], "radius": 0.5,
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.7, 0.3, 0.2]}}},
        "metal": {"type": "sphere", "center": [0.6, 0.5, 0], "radius": 0.5,
                  "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.3, "material": "Al"}},
    })



def thin_lens_scene(size=16, rfilter="box"):
    """Two spheres under an area light through a wide-aperture thin lens focused on the near
    one (the far one is blurred), on a film of ``size``² with reconstruction filter ``rfilter``."""
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "thinlens", "fov": 40, "aperture_radius": 0.25, "focus_distance": 3.0,
                   "to_world": mi.ScalarTransform4f().look_at([0, 0.5, 4], [0, 0.3, 0], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": rfilter}}},
        "light": {"type": "rectangle",
                  "to_world": mi.ScalarTransform4f().translate([0, 3, 1]).rotate([1, 0, 0], 90).scale(0.8),
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [8.0, 8.0, 8.0]}}},
        "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90).scale(4),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.6, 0.6, 0.6]}}},
        "near": {"type": "sphere", "center": [-0.5, 0.4, 1.0], "radius": 0.4,
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.8, 0.2, 0.2]}}},
        "far": {"type": "sphere", "center": [0.8, 0.6, -2.0], "radius": 0.6,
                "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.2, "material": "Au"}},
    })

@pytest.fixture(scope="session")
def envmap_path(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("env") / "sky.exr")
    write_envmap(path)
    return path


UNBIASED_SIZE = 16   # the image size of the scenes of the unbiasedness tests


@pytest.fixture(scope="session")
def scenes(envmap_path):
    """The unbiasedness tests' scenes: the Cornell box and the environment-lit one, 16²."""
    return {"cornell": load_cornell(UNBIASED_SIZE), "envmap": envmap_scene(envmap_path, UNBIASED_SIZE)}


@pytest.fixture(scope="session")
def mitsuba_path(scenes):
    """Mitsuba's own path integrator run by Mitsuba (mi.render), by (scene, max_depth 2 or 6):
    the image-mean luminance of 64 renders of 128 spp and its standard error from their
    spread (63 degrees of freedom), as the keys of a render's stats (reference.z_score)."""
    from reference import path_replicates

    return {(name, depth): path_replicates(scene, depth, 64, 128, seed=5000).stats
            for name, scene in scenes.items() for depth in (2, 6)}


@pytest.fixture(scope="session")
def smoke(tmp_path_factory):
    """A copy of the workflow in which `snakemake figures --cores 2` (smoke) has run, once
    per session for tests/workflow/test_pipeline.py and tests/claims/ (a fixture of a test
    module would run once per module that imports it)."""
    from snakemake_run import copy_workflow, snakemake

    wd = copy_workflow(tmp_path_factory.mktemp("smoke") / "wf", copy_src=True)
    snakemake(wd, "figures", "--cores", "2", "--config", "budget=smoke")
    return wd
