"""Material-id images (the top row of the supplemental's Fig. 1) and scene validation.

Every shape of a test scene carries a BSDF with the Mitsuba id ``mat-<Table 1 id>``
(emitters' shapes may use ``mat-emitter``).  :func:`material_id_map` traces one
primary ray through each pixel centre and looks up the material of the hit shape;
:func:`validate_scene` checks a scene file for missing assets and unlabelled shapes.
Call :func:`localbalance.backend.set_variant` before using either.

Note: ``mi.load_file`` merges shapes that share a BSDF (``optimize=True``), so shape
ids may be lost while BSDF ids stay; the material map works either way.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .materials import EMITTER_ID, MATERIAL_IDS, PREFIX

#: One sRGB colour per Table 1 id (in MATERIAL_IDS order), for colouring id maps; further
#: ids take the hues of id_colours.
TABLE_COLOURS = np.array([
    [0.85, 0.85, 0.85], [0.80, 0.15, 0.12], [0.20, 0.65, 0.20], [0.55, 0.60, 0.70],
    [0.85, 0.95, 1.00], [0.35, 0.40, 0.55], [0.85, 0.45, 0.25], [0.55, 0.50, 0.45],
    [1.00, 0.80, 0.10], [0.45, 0.30, 0.55], [0.40, 0.45, 0.90], [0.10, 0.55, 0.55],
    [0.75, 0.35, 0.60]])
BACKGROUND = np.zeros(3)
GOLDEN = (np.sqrt(5) - 1) / 2   # hue step of the further ids: each new hue far from the last ones


def id_colours(count: int) -> np.ndarray:
    """(count, 3) sRGB colours of ids 0 … count − 1: TABLE_COLOURS, then hues stepped by
    the golden ratio (saturation 0.6, value 0.85), so that any number of materials has one."""
    hue = (np.arange(max(count - len(TABLE_COLOURS), 0)) * GOLDEN) % 1.0
    k = (np.array([5.0, 3.0, 1.0]) + 6.0 * hue[:, None]) % 6.0          # HSV to RGB, per channel
    further = 0.85 * (1.0 - 0.6 * np.clip(np.minimum(k, 4.0 - k), 0.0, 1.0))
    return np.vstack([TABLE_COLOURS[:count], further])


class SceneError(ValueError):
    """A scene file is unusable; the one-line message names the file and the shape."""


def _mi():
    import mitsuba as mi
    return mi


def shape_index_map(scene) -> np.ndarray:
    """(H, W) index into ``scene.shapes()`` of the shape seen through each pixel centre (-1: none)."""
    import drjit as dr
    mi = _mi()
    sensor = scene.sensors()[0]
    width, height = sensor.film().crop_size()
    y, x = np.mgrid[0:height, 0:width]
    pos = mi.Point2f(((x.ravel() + 0.5) / width).astype(np.float32),
                     ((y.ravel() + 0.5) / height).astype(np.float32))
    ray, _ = sensor.sample_ray(0.0, 0.5, pos, mi.Point2f(0.5, 0.5))
    si = scene.ray_intersect(ray)
    hit = np.asarray(dr.reinterpret_array(mi.UInt32, si.shape))
    ids = np.asarray(dr.reinterpret_array(mi.UInt32, scene.shapes_dr()))
    index = np.full(hit.shape, -1, dtype=np.int64)
    valid = np.asarray(si.is_valid())
    for i, registry_id in enumerate(ids):
        index[valid & (hit == registry_id)] = i
    return index.reshape(height, width)


def shape_material(shape) -> int:
    """Index into MATERIAL_IDS of a shape's BSDF id; -1 for emitters' ``mat-emitter``."""
    ident = shape.bsdf().id()
    if ident == EMITTER_ID and shape.is_emitter():
        return -1
    if ident.startswith(PREFIX) and ident[len(PREFIX):] in MATERIAL_IDS:
        return MATERIAL_IDS.index(ident[len(PREFIX):])
    raise SceneError(f"shape {shape.id() or '(unnamed)'!r}: BSDF id {ident!r} is not a Table 1 "
                     f"'{PREFIX}<id>'" + (" or emitter's" if shape.is_emitter() else ""))


def material_id_map(scene) -> np.ndarray:
    """(H, W) index into MATERIAL_IDS seen through each pixel centre (-1: background, emitters)."""
    lookup = np.array([shape_material(s) for s in scene.shapes()] + [-1])
    return lookup[shape_index_map(scene)]  # index -1 picks the trailing background entry


def colour_id_map(ids: np.ndarray) -> np.ndarray:
    """(H, W, 3) sRGB image of an id map (-1: background, black), coloured by id_colours."""
    ids = np.asarray(ids)
    return np.vstack([id_colours(max(len(MATERIAL_IDS), int(ids.max(initial=-1)) + 1)), BACKGROUND])[ids]


def _asset_files(root: ET.Element):
    """(owner, file name) of every ``<string name="filename">`` in a scene XML."""
    for owner in root.iter():
        for child in owner:
            if child.tag == "string" and child.get("name") == "filename":
                yield owner, child.get("value")


def validate_scene(path: str | os.PathLike):
    """Load a scene after checking it; raise SceneError naming the file and the shape.

    Checks that every asset a ``filename`` names exists beside the scene file and
    that every shape's BSDF carries a Table 1 id (or ``mat-emitter`` on an emitter).
    Returns the loaded scene.
    """
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"{path}: scene file not found")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        raise SceneError(f"{path}: not valid XML ({err})") from None
    for owner, name in _asset_files(root):
        if not (path.parent / name).is_file():
            what = owner.get("id") or owner.get("type")
            raise SceneError(f"{path}: {owner.tag} {what!r} needs missing asset {name!r}")
    try:
        scene = _mi().load_file(os.fspath(path), optimize=False)  # keep each shape and its id
    except RuntimeError as err:
        raise SceneError(f"{path}: Mitsuba cannot load it: {str(err).splitlines()[0]}") from None
    for shape in scene.shapes():
        try:
            shape_material(shape)
        except SceneError as err:
            raise SceneError(f"{path}: {err}") from None
    return scene
