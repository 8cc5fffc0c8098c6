"""Display of HDR images: exposure, then colour-science's sRGB encoding (IEC 61966-2-1)."""

from __future__ import annotations

import numpy as np


def tonemap(rgb: np.ndarray, exposure: float = 0.0) -> np.ndarray:
    """Linear (H, W, 3) radiance -> sRGB-encoded display values in [0, 1].

    ``exposure`` in stops scales the radiance by 2**exposure; values above 1 clip.
    """
    import colour  # slow to import; only the plotting jobs need it

    linear = np.clip(np.nan_to_num(np.asarray(rgb, dtype=np.float64)) * 2.0**exposure, 0.0, 1.0)
    return np.clip(colour.cctf_encoding(linear, function="sRGB"), 0.0, 1.0)
