"""Read and write float32 OpenEXR images with named channels (the ``OpenEXR.File`` API)."""

from __future__ import annotations

import os

import numpy as np
import OpenEXR

from .atomic import atomic_path

RGB = ("R", "G", "B")


def write_exr(path: str | os.PathLike, channels: dict[str, np.ndarray]) -> None:
    """Write ``{name: (H, W) array}`` as float32 channels, atomically (ZIP compressed)."""
    if not channels:
        raise ValueError("write_exr: no channels given")
    data = {name: np.ascontiguousarray(value, dtype=np.float32) for name, value in channels.items()}
    shapes = {v.shape for v in data.values()}
    if len(shapes) != 1 or len(next(iter(shapes))) != 2:
        raise ValueError(f"write_exr: channels must share one (H, W) shape, got {sorted(shapes)}")
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with atomic_path(path) as tmp:
        OpenEXR.File(header, data).write(tmp)


def write_rgb(path: str | os.PathLike, image: np.ndarray) -> None:
    """Write an (H, W, 3) array as an RGB EXR."""
    write_exr(path, {c: image[..., i] for i, c in enumerate(RGB)})


def read_exr(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Read every channel of an EXR as ``{name: (H, W) float32 array}``."""
    with OpenEXR.File(os.fspath(path), separate_channels=True) as f:
        return {name: np.array(ch.pixels, dtype=np.float32) for name, ch in f.channels().items()}


def read_rgb(path: str | os.PathLike) -> np.ndarray:
    """Read the R, G, B channels of an EXR as an (H, W, 3) array."""
    channels = read_exr(path)
    return np.stack([channels[c] for c in RGB], axis=-1)
