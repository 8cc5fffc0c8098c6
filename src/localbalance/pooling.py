"""Spatial pooling of per-pixel learning sums, guided by the primary hits (a cross-bilateral filter).

Neighbouring pixels that see the same surface under the same light want nearly the same
weights, so a pixel may add its neighbours' sums to its own. The filter's weight of a
neighbour falls with the difference of what the renderer knows at the primary hit: the
normal, the albedo, the depth, and the fraction of light samples that reached their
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
    "albedo": 0.1,   # |Δ albedo| over RGB
    "depth": 0.05,   # relative: |Δd| / d
    "lit": 0.2,      # Δ of the fraction of light samples that reached their emitter
}


def guides(sums: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Per pixel: the mean normal, albedo, depth and lit fraction of the learning samples."""
    n = sums["count"]
    lights = np.atleast_2d(sums["picks"])[:, 0]
    return {"normal": sums["normal"] / n[:, None], "albedo": sums["albedo"] / n[:, None],
            "depth": sums["depth"] / n,
            # a prior of one half-lit sample keeps pixels without light samples finite
            "lit": (sums["lit"] + 0.5) / (lights + 1.0)}


def _shift(array: np.ndarray, dy: int, dx: int) -> tuple[np.ndarray, np.ndarray]:
    """``array`` (H, W, ...) moved so that [y, x] holds [y + dy, x + dx], and where that exists."""
    H, W = array.shape[:2]
    out = np.zeros_like(array)
    inside = np.zeros((H, W), dtype=bool)
    ys, yd = slice(max(dy, 0), H + min(dy, 0)), slice(max(-dy, 0), H + min(-dy, 0))
    xs, xd = slice(max(dx, 0), W + min(dx, 0)), slice(max(-dx, 0), W + min(-dx, 0))
    out[yd, xd] = array[ys, xs]
    inside[yd, xd] = True
    return out, inside


def kernel(features: dict[str, np.ndarray], size: tuple[int, int]) -> list[tuple[int, int, np.ndarray]]:
    """(dy, dx, weight per pixel) for every offset of the window; the weight of the pixel
    itself is 1."""
    width, height = size
    grid = {k: v.reshape(height, width, -1) for k, v in features.items()}
    depth = grid["depth"][..., 0]
    out = []
    for dy in range(-RADIUS, RADIUS + 1):
        for dx in range(-RADIUS, RADIUS + 1):
            exponent = np.zeros((height, width))
            for name, scale in SCALE.items():
                moved, inside = _shift(grid[name], dy, dx)
                diff = np.sum((moved - grid[name]) ** 2, axis=-1)
                if name == "depth":
                    diff /= np.maximum(np.maximum(depth, moved[..., 0]), 1e-12) ** 2
                exponent += diff / scale ** 2
            out.append((dy, dx, np.where(inside, np.exp(-0.5 * exponent), 0.0).ravel()))
    return out


def pool(sums: dict[str, np.ndarray], weights: list[tuple[int, int, np.ndarray]],
         size: tuple[int, int]) -> dict[str, np.ndarray]:
    """Every per-pixel sum replaced by the kernel-weighted sum over its window."""
    width, height = size
    out = {}
    for name, value in sums.items():
        grid = value.reshape(height, width, -1)
        total = np.zeros_like(grid)
        for dy, dx, w in weights:
            moved, _ = _shift(grid, dy, dx)
            total += w.reshape(height, width, 1) * moved
        out[name] = total.reshape(value.shape)
    return out
