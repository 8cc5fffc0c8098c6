"""Render a scene's ``preview.png``: material ids | direct (max_depth 2) | global illumination.

Tone mapping: linear radiance clipped at 1, then the sRGB transfer curve, 8 bits.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from localbalance.backend import set_variant

SIZE, SPP = 128, 256


def srgb8(linear: np.ndarray) -> np.ndarray:
    """8-bit sRGB of linear RGB values (clipped to [0, 1])."""
    x = np.clip(linear, 0.0, 1.0)
    return np.round(255 * np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)).astype(np.uint8)


def write_preview(scene_file: Path, size: int = SIZE, spp: int = SPP) -> Path:
    """Render the three panels of ``scene_file`` side by side into ``preview.png`` beside it."""
    set_variant("llvm_ad_rgb")
    import mitsuba as mi

    from localbalance.matid import colour_id_map, material_id_map

    scene = mi.load_file(str(scene_file), resx=size, resy=size, spp=spp)
    panels = [np.round(255 * colour_id_map(material_id_map(scene))).astype(np.uint8)]
    for depth in (2, -1):
        image = mi.render(scene, integrator=mi.load_dict({"type": "path", "max_depth": depth}), seed=1)
        panels.append(srgb8(np.asarray(image)))
    out = Path(scene_file).parent / "preview.png"
    bitmap = mi.Bitmap(np.ascontiguousarray(np.concatenate(panels, axis=1)), mi.Bitmap.PixelFormat.RGB)
    bitmap.set_srgb_gamma(True)
    bitmap.write(str(out))
    return out
