"""Generate the four test scenes of the supplemental (its Section 1 and Table 1).

    python scenes/generate.py [--out DIR] [--previews] [NAME ...]

writes ``DIR/<name>/scene.xml`` and the assets it needs (default DIR: this folder),
deterministically: rerunning reproduces the committed files byte for byte
(``tests/test_scenes.py`` checks it).  ``--previews`` also renders each folder's
``preview.png`` (material ids, direct and global illumination; not byte-reproducible).
The BSDFs come from ``config/materials.yaml`` (Table 1), through ``builder.SceneXML``.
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
    (``cornell-box``) or, reversed, facing the ceiling (``cornell-indirect``).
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
    u, v = ((hx, 0, 0), (0, 0, -hz)) if light_up else ((hx, 0, 0), (0, 0, hz))
    s.shape("rectangle", "light", "emitter", matrix=rect((0, 0.98, 0), u, v), radiance=CORNELL_RADIANCE)
    return s


def cornell_box(folder: Path) -> SceneXML:
    return cornell(light_up=False)


def cornell_indirect(folder: Path) -> SceneXML:
    return cornell(light_up=True)


SCENES = {
    "cornell-box": cornell_box,
    "cornell-indirect": cornell_indirect,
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
    parser.add_argument("names", nargs="*", choices=[*SCENES, []], help="scenes (default: all)")
    parser.add_argument("--out", type=Path, default=HERE, help="output folder (default: scenes/)")
    parser.add_argument("--previews", action="store_true", help="also render preview.png")
    args = parser.parse_args(argv)
    files = generate(args.out, args.names or list(SCENES))
    if args.previews:
        import preview
        for path in files:
            preview.write_preview(path)


if __name__ == "__main__":
    main()
