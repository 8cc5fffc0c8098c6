"""Load any Mitsuba 3 scene file, at a film size of the caller's choice.

Scene files need not declare ``$resx``/``$resy``: the films are resized in the parsed
scene before it is built. Errors carry Mitsuba's whole message on one line.
"""

from __future__ import annotations

import os


class SceneLoadError(ValueError):
    """A scene file that cannot be loaded, or a bad film size; the message says why."""


def parse_resolution(text: str) -> tuple[int, int]:
    """``R`` (square) or ``WxH``, both positive -> (W, H); ValueError otherwise."""
    parts = str(text).lower().split("x")
    try:
        values = [int(p) for p in parts]
    except ValueError:
        values = []
    if len(values) not in (1, 2) or min(values, default=0) <= 0:
        raise ValueError(f"must be R or WxH with positive integers, got {text!r}")
    return (values[0], values[-1])


def lattice_size(film_size: tuple[int, int], stride: int) -> tuple[int, int]:
    """(width, height) of the lattice of stride ``stride`` on a film of ``film_size``:
    every stride-th pixel of each axis."""
    return film_size[0] // stride, film_size[1] // stride


def _resize_films(state, size: tuple[int, int]) -> None:
    """Make every film of a parsed scene ``size`` (W, H), uncropped; a sensor without one gets an hdrfilm."""
    import mitsuba as mi

    nodes = state.nodes

    def has_film(node) -> bool:
        return any(isinstance(v, mi.Properties.ResolvedReference) and nodes[v.index()].type == mi.ObjectType.Film
                   for _, v in node.props.items())

    for i in [i for i, node in enumerate(nodes) if node.type == mi.ObjectType.Sensor and not has_film(node)]:
        film = mi.parser.SceneNode()
        film.type = mi.ObjectType.Film
        film.props.set_plugin_name("hdrfilm")
        nodes.append(film)
        nodes[i].props["film"] = mi.Properties.ResolvedReference(len(nodes) - 1)
    for node in nodes:
        if node.type == mi.ObjectType.Film:
            node.props["width"], node.props["height"] = size
            for key in ("crop_offset_x", "crop_offset_y", "crop_width", "crop_height"):
                if key in node.props:
                    del node.props[key]


def load_scene(path: str, size: tuple[int, int] | None):
    """Load any Mitsuba 3 scene file, as ``mi.load_file`` does; ``size`` (W, H) overrides its film size.

    The films are resized in the parsed scene before it is built, so the file needs no
    $resx/$resy; a file that declares them gets them as well.
    """
    import mitsuba as mi

    if not os.path.isfile(path):
        raise SceneLoadError(f"scene: no such file {path!r}")
    config = mi.parser.ParserConfig(mi.variant())
    config.unused_parameters = mi.LogLevel.Debug   # a scene need not declare $resx/$resy
    params = {"resx": str(size[0]), "resy": str(size[1])} if size else {}
    resolver = mi.file_resolver()
    beside = mi.FileResolver(resolver)
    beside.prepend(os.path.dirname(os.path.abspath(path)))   # the scene's assets, as mi.load_file finds them
    mi.set_file_resolver(beside)
    try:
        state = mi.parser.parse_file(config, path, **params)
        mi.parser.transform_all(config, state)
        if size:
            _resize_films(state, size)
        scene = mi.parser.instantiate(config, state)
    except RuntimeError as e:
        # What Mitsuba raises for a file it cannot load (its C++ exceptions reach Python as
        # RuntimeError, the message often on several lines); anything else is a bug of
        # ours and keeps its traceback.
        message = " ".join(line.strip() for line in str(e).splitlines() if line.strip()) or type(e).__name__
        raise SceneLoadError(f"scene: cannot load {path!r}: {message}") from None
    finally:
        mi.set_file_resolver(resolver)
    if not isinstance(scene, mi.Scene) or not scene.sensors():
        raise SceneLoadError(f"scene: {path!r} must be a <scene> with a sensor")
    return scene
