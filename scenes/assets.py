"""Deterministic numpy generators of the statue scene's assets: the statue mesh
(binary PLY) and the high-frequency HDR sky (equirectangular EXR).

Both depend only on their parameters and a fixed seed; the PLY is written byte by
byte here and the EXR through ``localbalance.files.exr`` (ZIP compressed, float32).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from localbalance.files.exr import write_rgb

# --- the statue: a draped figure as a displaced surface of revolution ----------------

# Meridian (radius, height) of the figure, bottom to top: pedestal, robe, waist, chest,
# shoulders, neck, head.  It folds back on itself (shoulders over the waist, chin over the
# neck), so the surface overhangs and shadows itself.
PROFILE = np.array([
    (0.0, 0.0), (0.30, 0.0), (0.30, 0.06), (0.26, 0.08), (0.16, 0.09), (0.18, 0.12),
    (0.21, 0.22), (0.21, 0.35), (0.15, 0.48), (0.19, 0.58), (0.23, 0.67), (0.20, 0.72),
    (0.07, 0.75), (0.06, 0.80), (0.11, 0.83), (0.12, 0.90), (0.09, 0.96), (0.0, 0.985)])


def _smoothstep(a: float, b: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def _meridian(rings: int) -> np.ndarray:
    """``rings`` (radius, height) samples of PROFILE, uniform in arc length, smoothed."""
    seg = np.linalg.norm(np.diff(PROFILE, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    s = np.linspace(0.0, arc[-1], rings)
    curve = np.stack([np.interp(s, arc, PROFILE[:, 0]), np.interp(s, arc, PROFILE[:, 1])], axis=1)
    kernel = np.hanning(9)[1:-1]
    kernel /= kernel.sum()
    padded = np.pad(curve, ((3, 3), (0, 0)), mode="edge")
    smooth = np.stack([np.convolve(padded[:, i], kernel, mode="valid") for i in range(2)], axis=1)
    smooth[[0, -1], 0] = 0.0  # the poles stay on the axis
    return smooth


def statue_surface(rings: int = 258, sectors: int = 256):
    """Vertices (N, 3), faces (F, 3) and smooth vertex normals of the statue.

    The radius is displaced by deep drapery folds, two arm-like bulges (concave where
    they meet the body) and fine ripples; the ``rings - 2`` inner rings of ``sectors``
    vertices are closed by a fan at each pole.  Height ~1, standing on y = 0.
    """
    curve = _meridian(rings)
    radius, height = curve[1:-1, 0][:, None], curve[1:-1, 1][:, None]
    phi = 2 * np.pi * np.arange(sectors)[None, :] / sectors
    robe = _smoothstep(0.10, 0.16, height) * (1 - _smoothstep(0.62, 0.70, height))
    folds = ((1 + np.cos(7 * phi + 9 * height + 1.5 * np.sin(11 * height))) / 2) ** 6
    arms = sum(np.exp(-((np.angle(np.exp(1j * (phi - c)))) / 0.32) ** 2) for c in (0.0, np.pi))
    arms = arms * _smoothstep(0.36, 0.44, height) * (1 - _smoothstep(0.64, 0.70, height))
    head = _smoothstep(0.80, 0.84, height)
    ripples = (0.010 * np.sin(41 * phi) * np.sin(83 * height) + 0.006 * np.sin(23 * phi + 61 * height)
               + 0.012 * head * np.sin(60 * phi) ** 2)
    r = radius * (1 + 0.15 * np.cos(2 * phi) * (1 - head)) * (1 - 0.28 * robe * folds) \
        * (1 + 0.45 * arms) + radius / (radius + 0.02) * ripples
    rings_xyz = np.stack([r * np.cos(phi), np.broadcast_to(height, r.shape), r * np.sin(phi)], axis=-1)
    poles = [[0.0, curve[0, 1], 0.0]], [[0.0, curve[-1, 1], 0.0]]
    vertices = np.concatenate([poles[0], rings_xyz.reshape(-1, 3), poles[1]])
    faces = _grid_faces(rings - 2, sectors)
    return vertices, faces, vertex_normals(vertices, faces)


def _grid_faces(n_rings: int, sectors: int) -> np.ndarray:
    """Triangles of a closed ring grid with poles 0 (bottom) and last (top), outward-facing."""
    top = 1 + n_rings * sectors
    ring = lambda k: 1 + k * sectors + np.arange(sectors)  # noqa: E731
    nxt = lambda idx: np.roll(idx, -1)  # noqa: E731
    tris = [np.stack([np.zeros(sectors, int), ring(0), nxt(ring(0))], axis=1)]
    for k in range(n_rings - 1):
        a, b = ring(k), ring(k + 1)
        tris += [np.stack([a, b, nxt(a)], axis=1), np.stack([nxt(a), b, nxt(b)], axis=1)]
    last = ring(n_rings - 1)
    tris.append(np.stack([last, np.full(sectors, top), nxt(last)], axis=1))
    return np.concatenate(tris).astype(np.int32)


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted smooth vertex normals."""
    p = vertices[faces]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normals = np.zeros_like(vertices)
    for corner in range(3):
        np.add.at(normals, faces[:, corner], face_n)
    return normals / np.linalg.norm(normals, axis=1, keepdims=True)


def write_ply(path: Path, vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray) -> None:
    """Binary little-endian PLY with float32 positions and normals, int32 triangles."""
    vertex = np.concatenate([vertices, normals], axis=1).astype("<f4")
    face = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face["n"], face["v"] = 3, faces
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(vertex)}\n"
              + "".join(f"property float {c}\n" for c in ("x", "y", "z", "nx", "ny", "nz"))
              + f"element face {len(face)}\nproperty list uchar int vertex_indices\nend_header\n")
    Path(path).write_bytes(header.encode("ascii") + vertex.tobytes() + face.tobytes())


# --- the sky: equirectangular HDR environment with a sun and a few sharp highlights ---

SUN = {"direction": (-0.45, 0.62, 0.64), "radius_deg": 1.2, "radiance": (5000.0, 4500.0, 3800.0)}
HIGHLIGHTS = [  # (direction, angular radius in degrees, radiance): small, very bright sources
    ((0.85, 0.35, -0.40), 0.4, (1500.0, 1500.0, 1600.0)),
    ((-0.70, 0.25, -0.67), 0.3, (2500.0, 2200.0, 2000.0)),
    ((0.20, 0.15, 0.97), 0.5, (800.0, 850.0, 900.0)),
    ((0.55, 0.80, 0.25), 0.35, (1200.0, 1200.0, 1200.0)),
]
ZENITH, HORIZON, GROUND = np.array([0.06, 0.12, 0.30]), np.array([0.35, 0.38, 0.45]), np.array([0.05, 0.04, 0.03])
CLOUD = 0.6


def envmap_directions(width: int, height: int) -> np.ndarray:
    """(H, W, 3) unit directions of the pixel centres in Mitsuba's ``envmap`` convention
    (+y up; u = atan2(x, -z) / 2pi, v = acos(y) / pi)."""
    theta = np.pi * (np.arange(height) + 0.5) / height
    phi = 2 * np.pi * (np.arange(width) + 0.5) / width
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    return np.stack([st * np.sin(phi), np.broadcast_to(ct, (height, width)), -st * np.cos(phi)], axis=-1)


def _value_noise(rng: np.random.Generator, shape, cells) -> np.ndarray:
    """Bilinearly interpolated lattice noise in [0, 1], periodic in longitude."""
    h, w = shape
    lattice = rng.random((cells[0] + 1, cells[1]))
    y = np.linspace(0, cells[0], h, endpoint=False)[:, None] + 0.5 * cells[0] / h
    x = np.linspace(0, cells[1], w, endpoint=False)[None, :]
    y0, x0 = np.floor(y).astype(int), np.floor(x).astype(int)
    fy, fx = y - y0, x - x0
    x1 = (x0 + 1) % cells[1]
    top = lattice[y0, x0] * (1 - fx) + lattice[y0, x1] * fx
    bottom = lattice[np.minimum(y0 + 1, cells[0]), x0] * (1 - fx) + lattice[np.minimum(y0 + 1, cells[0]), x1] * fx
    return top * (1 - fy) + bottom * fy


def sky_image(width: int = 1024, height: int = 512, seed: int = 2020) -> np.ndarray:
    """(H, W, 3) float32 radiance: blue sky with fractal clouds, dark ground, sun, highlights.

    Values are rounded to half-float precision, so that the EXR compresses well.
    """
    d = envmap_directions(width, height)
    up = d[..., 1:2]
    rng = np.random.default_rng(seed)
    clouds = sum(0.5 ** o * _value_noise(rng, (height, width), (4 * 2 ** o, 8 * 2 ** o)) for o in range(6))
    clouds = _smoothstep(0.95, 1.35, clouds)[..., None] * _smoothstep(0.02, 0.15, up)
    sky = ZENITH + (HORIZON - ZENITH) * (1 - np.clip(up, 0, 1)) ** 3
    sky = sky * (1 - clouds) + CLOUD * clouds
    image = np.where(up > 0, sky, GROUND)
    for direction, radius_deg, radiance in [(SUN["direction"], SUN["radius_deg"], SUN["radiance"])] + HIGHLIGHTS:
        axis = np.asarray(direction) / np.linalg.norm(direction)
        inside = d @ axis > np.cos(np.radians(radius_deg))
        image[inside] = radiance
    return image.astype(np.float16).astype(np.float32)


def write_sky(path: Path, **kwargs) -> None:
    """Write :func:`sky_image` as an RGB EXR."""
    write_rgb(path, sky_image(**kwargs))
