"""Render a scene's ``preview.png``: material ids | direct (max_depth 2) | global illumination.

Tone mapping: localbalance.figures.tonemap (clip at 1, colour-science's sRGB encoding), 8 bits.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from localbalance.backend import set_variant
from localbalance.figures.tonemap import tonemap

SIZE, SPP = 128, 256


def write_preview(scene_file: Path, size: int = SIZE, spp: int = SPP) -> Path:
    """Render the three panels of ``scene_file`` side by side into ``preview.png`` beside it."""
    set_variant("llvm_ad_rgb")
    import mitsuba as mi

    from localbalance.files.matid import colour_id_map, material_id_map

    scene = mi.load_file(str(scene_file), resx=size, resy=size, spp=spp)
    panels = [np.round(255 * colour_id_map(material_id_map(scene))).astype(np.uint8)]
    for depth in (2, -1):
        image = mi.render(scene, integrator=mi.load_dict({"type": "path", "max_depth": depth}), seed=1)
        panels.append(np.round(255 * tonemap(np.asarray(image))).astype(np.uint8))
    out = Path(scene_file).parent / "preview.png"
    bitmap = mi.Bitmap(np.ascontiguousarray(np.concatenate(panels, axis=1)), mi.Bitmap.PixelFormat.RGB)
    bitmap.set_srgb_gamma(True)
    bitmap.write(str(out))
    return out
