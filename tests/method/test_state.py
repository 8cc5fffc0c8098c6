"""State the core keeps between calls, and the errors it lets through: the emitter-scene
cache across scenes whose ids may be reused, and scene-load errors (Mitsuba's) apart from
bugs of ours."""

import gc

import mitsuba as mi
import pytest

from localbalance.files import scenes
from localbalance.files.scenes import SceneLoadError, load_scene
from localbalance.method import integrator as integ
from conftest import CORNELL


def lights(count):
    """A scene of ``count`` small area lights (and a camera)."""
    return mi.load_dict({
        "type": "scene", "sensor": {"type": "perspective"},
        **{f"light{i}": {"type": "sphere", "center": [3.0 * i, 0, 5], "radius": 0.5,
                         "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [1, 1, 1]}}}
           for i in range(count)}})


# light counts in turn: CPython may give a collected scene's id to the next scene, of
# another count
COUNTS = (1, 2, 2, 1)


def test_the_emitter_scene_follows_the_scene_not_its_id():
    """Scenes of 1 and 2 lights in turn, each collected before the next (so that a new
    scene may take the id of a collected one of another count): the emitter scene always
    has the scene's own lights.

    Caught: the cache keyed by id(scene) alone (a 2-light scene got the emitter scene of a
    collected 1-light one, and the other way round)."""
    integrator = integ.LocalBalanceIntegrator()
    for i in range(16):
        count = COUNTS[i % 4]
        scene = lights(count)
        assert len(integrator.emitter_scene(scene).shapes()) == count, f"scene {i}"
        del scene
        gc.collect()


def test_a_bug_of_ours_is_not_a_bad_scene_file(monkeypatch):
    """Only what Mitsuba raises for a file it cannot load becomes a SceneLoadError; an error
    in our own code (here in the film resizing) keeps its type and traceback.

    Caught: the bare ``except Exception`` of load_scene (the TypeError became "scene: cannot
    load ...")."""
    def broken(state, size):
        raise TypeError("a bug of ours")

    monkeypatch.setattr(scenes, "_resize_films", broken)
    with pytest.raises(TypeError, match="a bug of ours"):
        load_scene(CORNELL, (8, 8))


@pytest.mark.parametrize("xml,needle", [
    ("<scene version='3.0.0'><shape type='nonsense'/></scene>", "nonsense"),
    ("<scene version='3.0.0'><shape type='sphere'>", "cannot load"),
    ("<scene version='3.0.0'><shape type='ply'><string name='filename' value='missing.ply'/></shape></scene>",
     "missing.ply"),
    ("<scene version='3.0.0'><shape type='sphere'><float name='radius' value='x'/></shape></scene>", "cannot load"),
])
def test_what_mitsuba_raises_is_a_scene_load_error(tmp_path, xml, needle):
    """An unknown plugin, broken XML, a missing asset, a bad value: one SceneLoadError each."""
    path = tmp_path / "scene.xml"
    path.write_text(xml)
    with pytest.raises(SceneLoadError, match=needle):
        load_scene(str(path), None)
