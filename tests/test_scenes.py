"""The scenes: every configured one (config/config.yaml) loads, validates, has Table 1
materials and a consistent material-id image, and renders; the generated ones (those
scenes/generate.py builds) are reproduced byte for byte, show every Table 1 material
between them, and keep the properties their figures rely on; the validation errors.

Nothing here names a configured scene: a scene folder plus a config entry is tested as it
is (tests/workflow/test_extending.py)."""

import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import drjit as dr
import mitsuba as mi
import numpy as np
import pytest
import yaml

from localbalance.files.exr import read_rgb
from localbalance.files.materials import EMITTER_ID, MATERIAL_IDS, PREFIX, load_materials
from localbalance.files.matid import SceneError, material_id_map, shape_index_map, validate_scene
from localbalance.files.scenes import load_scene
from localbalance.measure.metrics import luminance

ROOT = Path(__file__).parents[1]
SCENES_DIR = ROOT / "scenes"
NAMES = tuple(yaml.safe_load((ROOT / "config/config.yaml").read_text())["scenes"])


def scene_file(name: str) -> Path:
    return SCENES_DIR / name / "scene.xml"


def render(scene, max_depth: int, spp: int = 16) -> np.ndarray:
    integrator = mi.load_dict({"type": "path", "max_depth": max_depth})
    return np.asarray(mi.render(scene, integrator=integrator, spp=spp, seed=7))


@pytest.fixture(scope="session")
def generated(tmp_path_factory) -> Path:
    """A fresh run of scenes/generate.py (every scene it builds) in a temporary folder."""
    out = tmp_path_factory.mktemp("generated")
    subprocess.run([sys.executable, str(SCENES_DIR / "generate.py"), "--out", str(out)], check=True)
    return out


@pytest.fixture(scope="module", params=NAMES)
def small(request):
    """(name, scene at 32 x 24 pixels), loaded as the renders load it (any scene file)."""
    return request.param, load_scene(str(scene_file(request.param)), (32, 24))


@pytest.mark.parametrize("name", NAMES)
def test_scene_validates(name):
    scene = validate_scene(scene_file(name))
    assert len(scene.sensors()) == 1 and len(scene.emitters()) >= 1


def test_resolution_override(small):
    _, scene = small
    assert tuple(scene.sensors()[0].film().size()) == (32, 24)


def test_every_bsdf_is_its_table_entry(small):
    _, scene = small
    table = load_materials()
    for shape in scene.shapes():
        bsdf, ident = shape.bsdf(), shape.bsdf().id()
        params = mi.traverse(bsdf)
        if ident == EMITTER_ID:
            assert shape.is_emitter() and np.allclose(params["reflectance.value"], 0)
            continue
        entry = table[ident.removeprefix("mat-")]
        if entry["type"] == "lambert":
            assert str(bsdf).startswith("SmoothDiffuse["), shape.id()
            np.testing.assert_allclose(np.ravel(params["reflectance.value"]), entry["albedo"], rtol=1e-6)
        else:
            assert str(bsdf).startswith("RoughConductor[") and "distribution = ggx" in str(bsdf), shape.id()
            np.testing.assert_allclose(params["alpha.value"], entry["roughness"], rtol=1e-6)
            np.testing.assert_allclose(np.ravel(params["eta.value"]), entry["eta"], rtol=1e-6)
            np.testing.assert_allclose(np.ravel(params["k.value"]), entry["k"], rtol=1e-6)


def xml_materials(path: Path) -> dict[str, str]:
    """{shape id: Table 1 id, or EMITTER_ID} of the shapes of a scene file that have an id,
    read from the XML itself (a <ref> to a BSDF or an inline <bsdf>)."""
    out = {}
    for shape in ET.parse(path).getroot().iter("shape"):
        bsdf = shape.find("ref") if shape.find("ref") is not None else shape.find("bsdf")
        if shape.get("id") and bsdf is not None and bsdf.get("id"):
            ident = bsdf.get("id")
            out[shape.get("id")] = ident if ident == EMITTER_ID else ident.removeprefix(PREFIX)
    return out


@pytest.mark.parametrize("name", NAMES)
def test_material_id_map_follows_the_scene_file(name):
    """Every pixel's material id is that of the shape seen there as the scene file assigns it
    (the XML read apart from Mitsuba), and the image shows at least one material.

    Caught: shape_material one id over (cyclically): every scene failed at its first shape."""
    path = scene_file(name)
    scene = validate_scene(path)           # optimize=False: every shape keeps its id
    ids, shapes = material_id_map(scene), shape_index_map(scene)
    assert ids.shape == shapes.shape and ids.min() >= -1 and ids.max() < len(MATERIAL_IDS)
    assigned = xml_materials(path)
    names = [s.id() for s in scene.shapes()]
    checked = 0
    for index in np.unique(shapes[shapes >= 0]):
        material = assigned.get(names[index])
        if material is None:
            continue
        expected = -1 if material == EMITTER_ID else MATERIAL_IDS.index(material)
        assert np.all(ids[shapes == index] == expected), f"{name}: shape {names[index]!r}"
        checked += 1
    assert checked >= 1 and (ids >= 0).any(), f"{name}: no material seen"


def test_generated_scenes_show_every_table_1_material(generated):
    """Between them, the generated scenes show each of Table 1's materials (Fig. 1's point).

    Caught: the bathtub's material 10 replaced by 11 in the bathroom (no other scene has 10)."""
    seen = set()
    for folder in sorted(p for p in generated.iterdir() if p.is_dir()):
        ids = material_id_map(load_scene(str(scene_file(folder.name)), (64, 48)))
        seen |= {MATERIAL_IDS[i] for i in np.unique(ids) if i >= 0}
    assert seen == set(MATERIAL_IDS), f"not seen: {sorted(set(MATERIAL_IDS) - seen)}"


@pytest.mark.parametrize("name", ["cornell-box", "cornell-indirect"])
def test_cornell_walls_are_not_mirrored(name):
    """The red wall on the left, the green one on the right, as in the supplemental."""
    ids = material_id_map(load_scene(str(scene_file(name)), (32, 24)))
    assert MATERIAL_IDS[ids[12, 2]] == "2" and MATERIAL_IDS[ids[12, -3]] == "3"


def test_renders_are_finite_and_lit(small):
    _, scene = small
    for depth in (2, -1):
        image = render(scene, depth)
        assert image.shape == (24, 32, 3) and np.all(np.isfinite(image))
        assert luminance(image).mean() > 1e-3


def test_indirect_cornell_floor_has_no_direct_light():
    # optimize=False: Mitsuba would otherwise merge the shapes that share a BSDF (and their ids)
    scene = mi.load_file(str(scene_file("cornell-indirect")), optimize=False, resx=32, resy=32)
    names = [s.id() for s in scene.shapes()]
    floor = shape_index_map(scene) == names.index("floor")
    assert floor.sum() > 50
    direct, full = (luminance(render(scene, depth, spp=64)) for depth in (2, -1))
    assert full[floor].mean() > 0.01
    assert direct[floor].mean() < 1e-4 * full[floor].mean()
    lit = mi.load_file(str(scene_file("cornell-box")), resx=32, resy=32)  # the light faces down
    assert luminance(render(lit, 2, spp=64))[floor].mean() > 0.3 * full[floor].mean()


def test_statue_assets():
    scene = mi.load_file(str(scene_file("statue")), resx=8, resy=8)
    statue = next(s for s in scene.shapes() if s.id() == "statue")
    assert statue.face_count() >= 100_000 and statue.has_vertex_normals()
    sky = luminance(read_rgb(SCENES_DIR / "statue" / "sky.exr"))
    assert sky.shape[0] >= 512 and sky.shape[1] >= 1024 and sky.shape[1] == 2 * sky.shape[0]
    assert sky.min() > 0 and sky.max() / sky.min() >= 1e4
    assert np.mean(sky > 100) < 1e-3  # the bright sources are small


def test_envmap_density_integrates_to_one():
    scene = mi.load_file(str(scene_file("statue")), resx=8, resy=8)
    env = next(e for e in scene.emitters() if e.is_environment())
    h, w = 2048, 4096  # midpoints of a grid 4x finer than the map's pixels
    theta = np.pi * (np.arange(h) + 0.5) / h
    phi = 2 * np.pi * (np.arange(w) + 0.5) / w
    t, p = (a.ravel() for a in np.meshgrid(theta, phi, indexing="ij"))
    d = mi.Vector3f(*(np.sin(t) * np.sin(p), np.cos(t), -np.sin(t) * np.cos(p)))
    it = dr.zeros(mi.Interaction3f)
    ds = dr.zeros(mi.DirectionSample3f)
    ds.d = d
    pdf = np.asarray(env.pdf_direction(it, ds))
    integral = np.sum(pdf * np.sin(t)) * (np.pi / h) * (2 * np.pi / w)
    assert integral == pytest.approx(1.0, abs=2e-3)
    # and sampling uses the same density: most samples go to the sun and highlights
    rng = np.random.default_rng(3)
    it.p = mi.Point3f(0, 1, 0)
    sample = mi.Point2f(*rng.random((2, 4096)).astype(np.float32))
    ds, _ = env.sample_direction(it, sample)
    np.testing.assert_allclose(np.asarray(env.pdf_direction(it, ds)), np.asarray(ds.pdf), rtol=1e-3)
    assert np.mean(np.asarray(ds.pdf) > 100) > 0.5


def test_generators_reproduce_committed_assets(generated):
    """Each scene the generator builds is its committed folder, byte for byte (READMEs and
    previews apart); scene folders it does not build (added by hand) are not its concern.

    Caught: a generated file edited by hand (the statue's scene.xml with one value changed);
    and the former version failed a scene added by hand with its config entry (tried with
    tests/workflow/test_extending.py's made-up scene, as test_material_id_map did with its
    EXPECTED_IDS; this module passes with it)."""
    folders = sorted(p.name for p in generated.iterdir() if p.is_dir())
    assert folders, "the generator builds no scene"
    for name in folders:
        made = sorted(p.relative_to(generated / name) for p in (generated / name).rglob("*") if p.is_file())
        committed = sorted(p.relative_to(SCENES_DIR / name) for p in (SCENES_DIR / name).rglob("*")
                           if p.is_file() and p.suffix not in (".md", ".png"))
        assert made == committed, name
        for rel in made:
            assert (generated / name / rel).read_bytes() == (SCENES_DIR / name / rel).read_bytes(), f"{name}/{rel}"


def test_missing_asset_names_file_and_shape(tmp_path):
    folder = shutil.copytree(SCENES_DIR / "statue", tmp_path / "statue")
    (folder / "statue.ply").unlink()
    with pytest.raises(SceneError) as err:
        validate_scene(folder / "scene.xml")
    message = str(err.value)
    assert str(folder / "scene.xml") in message and "'statue'" in message and "statue.ply" in message
    assert "\n" not in message


@pytest.mark.parametrize("change", ["drop", "emitter", "foreign"])
def test_shape_without_material_id_names_file_and_shape(tmp_path, change):
    folder = shutil.copytree(SCENES_DIR / "cornell-box", tmp_path / "cornell-box")
    path = folder / "scene.xml"
    tree = ET.parse(path)
    shape = tree.getroot().find("shape[@id='short-box']")
    ref = shape.find("ref")
    if change == "drop":  # Mitsuba then gives it an anonymous default diffuse BSDF
        shape.remove(ref)
    elif change == "emitter":
        ref.set("id", EMITTER_ID)
    else:
        ET.SubElement(tree.getroot(), "bsdf", type="diffuse", id="white")
        ref.set("id", "white")
    tree.write(path)
    with pytest.raises(SceneError) as err:
        validate_scene(path)
    assert str(path) in str(err.value) and "'short-box'" in str(err.value) and "\n" not in str(err.value)
