"""Generate the four test scenes of the supplemental (its Section 1 and Table 1).

    python scenes/generate.py [--out DIR] [--previews] [NAME ...]

writes ``DIR/<name>/scene.xml`` and the assets it needs (default DIR: this folder),
deterministically: rerunning reproduces the committed files byte for byte
(``tests/test_scenes.py`` checks it).  ``--previews`` also renders each folder's
``preview.png`` (material ids, direct and global illumination; not byte-reproducible).
The BSDFs come from ``src/localbalance/data/materials.yaml`` (Table 1), through ``builder.SceneXML``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))  # a fresh clone needs no install to regenerate

import assets  # noqa: E402  (scenes/ is this script's folder, hence on sys.path)
from builder import SceneXML, box, disk, rect  # noqa: E402

# Bitterli's Cornell box light: radiance and half-size (x, z) in a box of half-size 1.
CORNELL_RADIANCE = (17.0, 12.0, 4.0)
CORNELL_LIGHT = (0.235, 0.19)


def cornell(light_up: bool) -> SceneXML:
    """Cornell box [-1, 1]^3, open towards the camera, with a metallic tall and short box.

    The ceiling light is a one-sided rectangle just below the ceiling, facing down
    (``cornell-box``), or reversed, facing the ceiling (``cornell-indirect``); reversed,
    it hangs lower, so that its black back does not hide the lit ceiling above it.
    """
    s = SceneXML(fov=39.3, origin=(0.0, 0.0, 3.9), target=(0.0, 0.0, 0.0))
    walls = {  # id: (material, centre, u, v) with u x v pointing into the room
        "floor": ("1", (0, -1, 0), (0, 0, 1), (1, 0, 0)),
        "ceiling": ("1", (0, 1, 0), (1, 0, 0), (0, 0, 1)),
        "back-wall": ("1", (0, 0, -1), (1, 0, 0), (0, 1, 0)),
        "left-wall": ("2", (-1, 0, 0), (0, 1, 0), (0, 0, 1)),
        "right-wall": ("3", (1, 0, 0), (0, 0, 1), (0, 1, 0)),
    }
    for ident, (material, centre, u, v) in walls.items():
        s.shape("rectangle", ident, material, matrix=rect(centre, u, v))
    s.shape("cube", "tall-box", "4.a", matrix=box((-0.63, -1, -0.58), (-0.03, 0.2, 0.02), 17.0))
    s.shape("cube", "short-box", "5", matrix=box((0.03, -1, 0.0), (0.63, -0.4, 0.6), -17.0))
    hx, hz = CORNELL_LIGHT
    u, v, y = ((hx, 0, 0), (0, 0, -hz), 0.75) if light_up else ((hx, 0, 0), (0, 0, hz), 0.98)
    s.shape("rectangle", "light", "emitter", matrix=rect((0, y, 0), u, v), radiance=CORNELL_RADIANCE)
    return s


def cornell_box(folder: Path) -> SceneXML:
    return cornell(light_up=False)


def cornell_indirect(folder: Path) -> SceneXML:
    return cornell(light_up=True)


def statue(folder: Path) -> SceneXML:
    """The Lucy stand-in: a gold statue on a titanium-carbide table over a Lambert
    ground, outdoors under an HDR sky with a sun and sharp highlights (mostly direct light)."""
    assets.write_ply(folder / "statue.ply", *assets.statue_surface())
    assets.write_sky(folder / "sky.exr")
    s = SceneXML(fov=30.0, origin=(0.3, 1.3, 1.75), target=(0.0, 0.96, 0.0))
    s.emitter({"type": "envmap", "filename": "sky.exr"})
    s.shape("rectangle", "ground", "6", matrix=rect((0, 0, 0), (0, 0, 12), (12, 0, 0)))
    top = 0.76
    s.shape("cube", "table-top", "8", matrix=box((-0.6, top - 0.04, -0.45), (0.6, top, 0.45)))
    for i, (x, z) in enumerate([(-0.54, -0.39), (0.54, -0.39), (-0.54, 0.39), (0.54, 0.39)]):
        s.shape("cube", f"table-leg-{i}", "8", matrix=box((x - 0.03, 0, z - 0.03), (x + 0.03, top - 0.04, z + 0.03)))
    scale = np.diag([0.55, 0.55, 0.55, 1.0])
    scale[1, 3] = top
    s.shape("ply", "statue", "7", matrix=scale, filename="statue.ply")
    return s


# Bathroom room: x in [-2, 2], z in [-1.5, 1.5], height ROOM_H; tiles below TILE_H.
ROOM_H, TILE_H = 2.6, 1.2
WALLS = {  # id: (centre x, z; horizontal half-edge a with a x up pointing into the room)
    "back": ((0.0, -1.5), (2.0, 0.0, 0.0)),
    "front": ((0.0, 1.5), (-2.0, 0.0, 0.0)),
    "left": ((-2.0, 0.0), (0.0, 0.0, -1.5)),
    "right": ((2.0, 0.0), (0.0, 0.0, 1.5)),
}


def _capped_cylinder(s: SceneXML, ident: str, material: str, base, height: float, radius: float) -> None:
    """Upright cylinder on ``base`` closed by a disk on top (Mitsuba's cylinder is open)."""
    top = np.add(base, (0.0, height, 0.0))
    s.shape("cylinder", ident, material, p0=base, p1=top, radius=radius)
    s.shape("disk", ident + "-cap", material, matrix=disk(top, (0, 1, 0), radius))


def bathroom(folder: Path) -> SceneXML:
    """A small bathroom of simple primitives: near-mirror (4.b), glossy metals (4.c, 5, 7,
    10, 11), diffuse walls and tiles (1, 6, 9), small gold/aluminium objects; lit by a
    window (area light in the right wall) and a spherical lamp above the mirror."""
    s = SceneXML(fov=62.0, origin=(1.2, 1.45, 0.85), target=(-0.9, 0.85, -1.25))
    s.shape("rectangle", "floor", "6", matrix=rect((0, 0, 0), (0, 0, 1.5), (2, 0, 0)))
    s.shape("rectangle", "ceiling", "1", matrix=rect((0, ROOM_H, 0), (2, 0, 0), (0, 0, 1.5)))
    for wall, ((x, z), a) in WALLS.items():
        for band, material, y0, y1 in (("tiles", "9", 0.0, TILE_H), ("paint", "1", TILE_H, ROOM_H)):
            s.shape("rectangle", f"{wall}-wall-{band}", material,
                    matrix=rect((x, (y0 + y1) / 2, z), a, (0, (y1 - y0) / 2, 0)))
    s.shape("rectangle", "window", "emitter", matrix=rect((1.995, 1.75, -0.3), (0, 0, 0.5), (0, 0.45, 0)),
            radiance=(12.0, 13.0, 15.0))
    s.shape("sphere", "lamp", "emitter", center=(-0.65, 2.3, -1.3), radius=0.07, radiance=(60.0, 51.0, 38.0))
    s.shape("rectangle", "mirror", "4.b", matrix=rect((-0.65, 1.65, -1.495), (0.45, 0, 0), (0, 0.4, 0)))
    # vanity: cabinet, aluminium counter, ceramic basin, tap; small objects on the counter
    s.shape("cube", "vanity", "11", matrix=box((-1.15, 0, -1.5), (-0.15, 0.8, -0.95)))
    s.shape("cube", "counter", "4.c", matrix=box((-1.2, 0.8, -1.5), (-0.1, 0.84, -0.9)))
    s.shape("cube", "basin", "1", matrix=box((-0.9, 0.84, -1.38), (-0.4, 0.9, -1.02)))
    s.shape("cylinder", "tap", "4.c", p0=(-0.65, 0.84, -1.45), p1=(-0.65, 1.0, -1.45), radius=0.015)
    s.shape("cylinder", "spout", "4.c", p0=(-0.65, 1.0, -1.46), p1=(-0.65, 1.0, -1.34), radius=0.012)
    _capped_cylinder(s, "bottle", "4.c", (-0.28, 0.84, -1.2), 0.2, 0.035)
    _capped_cylinder(s, "soap-dish", "7", (-1.05, 0.84, -1.15), 0.03, 0.05)
    s.shape("sphere", "gold-ball", "7", center=(-0.3, 0.88, -1.02), radius=0.04)
    # bathtub along the left wall: custom-metal body, white inner face, tap, gold vase
    s.shape("cube", "bathtub", "10", matrix=box((-2.0, 0, -1.5), (-1.3, 0.58, 0.2)))
    s.shape("cube", "bathtub-inside", "1", matrix=box((-1.92, 0.58, -1.42), (-1.38, 0.585, 0.12)))
    s.shape("cylinder", "bath-tap", "4.c", p0=(-1.99, 0.75, -1.0), p1=(-1.8, 0.75, -1.0), radius=0.02)
    _capped_cylinder(s, "vase", "7", (-1.37, 0.585, 0.1), 0.25, 0.05)
    # copper towel radiator on the back wall
    for i, y in enumerate(np.arange(0.35, 1.4, 0.15)):
        s.shape("cylinder", f"radiator-bar-{i}", "5", p0=(0.35, y, -1.42), p1=(1.25, y, -1.42), radius=0.02)
    for i, x in enumerate((0.35, 1.25)):
        s.shape("cylinder", f"radiator-post-{i}", "5", p0=(x, 0.25, -1.42), p1=(x, 1.4, -1.42), radius=0.025)
    # stool under the window with an aluminium ball
    s.shape("cube", "stool", "11", matrix=box((1.5, 0, 0.45), (1.95, 0.45, 0.95)))
    s.shape("sphere", "stool-ball", "4.c", center=(1.72, 0.53, 0.7), radius=0.08)
    return s


SCENES = {
    "cornell-box": cornell_box,
    "cornell-indirect": cornell_indirect,
    "statue": statue,
    "bathroom": bathroom,
}


def generate(out: Path, names) -> list[Path]:
    """Write the scenes ``names`` under ``out``; return the scene files."""
    written = []
    for name in names:
        folder = out / name
        folder.mkdir(parents=True, exist_ok=True)
        SCENES[name](folder).write(folder / "scene.xml")
        written.append(folder / "scene.xml")
    return written


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", metavar="NAME", help=f"scenes (default: all of {', '.join(SCENES)})")
    parser.add_argument("--out", type=Path, default=HERE, help="output folder (default: scenes/)")
    parser.add_argument("--previews", action="store_true", help="also render preview.png")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.names) - set(SCENES))
    if unknown:
        parser.error(f"unknown scene(s) {', '.join(unknown)}; choose from {', '.join(SCENES)}")
    files = generate(args.out, args.names or list(SCENES))
    if args.previews:
        import preview
        for path in files:
            preview.write_preview(path)


if __name__ == "__main__":
    main()
