"""Spatial pooling of per-pixel learning sums, guided by the primary hits (a cross-bilateral filter).

Neighbouring pixels that see the same surface under the same light want nearly the same
weights, so a pixel may add its neighbours' sums to its own. The filter's weight of a
neighbour falls with the difference of what the renderer knows at the primary hit: the
normal, the material (the BSDF's number), the depth, and the fraction of light samples that reached their
emitter, which jumps at a shadow boundary, where the best α jumps too. None of these
depend on the weights, so they are summed over every learning iteration. The image stays
unbiased: pooling only changes which density each pixel samples with.
"""

from __future__ import annotations

import numpy as np

RADIUS = 2   # a (2R + 1)² window

# The filter's scale per guide: a neighbour whose guide differs by one scale has weight e^(−½).
SCALE = {
    "normal": 0.2,   # |Δn| of unit normals (about 11°)
    "material": 0.05,  # of the pixel's mean BSDF number: only the same material, or the same mix
    "depth": 0.05,   # relative: |Δd| / d
    "lit": 0.2,      # Δ of the fraction of light samples that reached their emitter
}


def guides(sums: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Per pixel: the mean normal, BSDF id, depth and lit fraction of the learning samples."""
    n = sums["count"]
    lights = np.atleast_2d(sums["picks"])[:, 0]
    return {"normal": sums["normal"] / n[:, None], "material": sums["material"] / n,
            "depth": sums["depth"] / n,
            # a prior of one half-lit sample keeps pixels without light samples finite
            "lit": (sums["lit"] + 0.5) / (lights + 1.0)}


def _windows(planes: np.ndarray):
    """For every offset (dy, dx) of the window, ``planes`` (C, H, W) moved by it: a view
    (C, H·(W + 2R)) whose [:, y·(W + 2R) + R + x] is ``planes[:, y + dy, x + dx]`` (zero
    beyond the image; the other columns are padding). Flat rows keep numpy's inner loops long."""
    C, H, W = planes.shape
    stride = W + 2 * RADIUS
    # a row more of padding above and below, so that every moved view lies inside
    flat = np.pad(planes, ((0, 0), (RADIUS + 1, RADIUS + 1), (RADIUS, RADIUS))).reshape(C, -1)
    start, length = (RADIUS + 1) * stride, H * stride
    for dy in range(-RADIUS, RADIUS + 1):
        for dx in range(-RADIUS, RADIUS + 1):
            o = start + dy * stride + dx
            yield flat[:, o:o + length]


def _pixels(windowed: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """The (C, H, W) pixels of a ``_windows``-shaped (C, H·(W + 2R)) array."""
    width, height = size
    return windowed.reshape(len(windowed), height, width + 2 * RADIUS)[:, :, RADIUS:RADIUS + width]


def _planes(arrays, size):
    """Per-pixel arrays (P,) or (P, C) as one (C, H, W) float32 stack, channel first (single
    precision: the filter's weights are themselves approximate, and it halves the time)."""
    width, height = size
    return np.concatenate([a.reshape(height * width, -1).T.reshape(-1, height, width)
                           for a in arrays]).astype(np.float32)


def kernel(features: dict[str, np.ndarray], size: tuple[int, int]) -> list[np.ndarray]:
    """The weight of every offset of the window, in ``_windows``' order and layout; a
    pixel's own weight is 1, and 0 beyond the image."""
    # the guides in units of their scales, then the depth (its scale is relative), then
    # a plane of ones that marks the image
    scaled = _planes([features[k] / SCALE[k] for k in SCALE if k != "depth"], size)
    depth = _planes([features["depth"]], size)
    windows = list(_windows(np.concatenate([scaled, depth, np.ones_like(depth)])))
    centre = windows[len(windows) // 2]   # the offset (0, 0)
    out = []
    for moved in windows:
        d, d_moved = centre[-2], moved[-2]
        exponent = np.square((d_moved - d) / (SCALE["depth"] * np.maximum(np.maximum(d, d_moved), 1e-12)))
        exponent += np.sum(np.square(moved[:-2] - centre[:-2]), axis=0)
        out.append(moved[-1] * np.exp(-0.5 * exponent))
    return out


def pool(sums: dict[str, np.ndarray], weights: list[np.ndarray], size: tuple[int, int]) -> dict[str, np.ndarray]:
    """Every per-pixel sum replaced by the kernel-weighted sum over its window."""
    names = list(sums)
    total, term = None, None
    for w, moved in zip(weights, _windows(_planes([sums[k] for k in names], size))):
        if total is None:
            total, term = np.zeros_like(moved), np.empty_like(moved)
        total += np.multiply(w, moved, out=term)
    total = _pixels(total, size)
    out, start = {}, 0
    for k in names:
        C = 1 if sums[k].ndim == 1 else sums[k].shape[1]
        out[k] = total[start:start + C].reshape(C, -1).T.reshape(sums[k].shape).astype(np.float64)
        start += C
    return out
