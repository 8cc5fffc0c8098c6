"""The render folder, written and read in one place.

A folder of `localbalance render` or `groundtruth` holds:

- ``image.exr``: the RGB mean;
- ``variance.exr``: per-pixel per-sample variances of the luminance, channel ``Y`` for
  eq. 2's (at a fixed primary hit, what the weights change) and ``image`` for the
  jittered image's (metrics.py says how both are measured);
- ``weights.exr``: the final weights, one channel per strategy (learning.STRATEGIES);
- ``weights_history.npz``: ``weights`` (K+1, H, W, S), before and after every iteration;
- ``stats.json``: V, T, ε and the rest of ``method.run``'s measurements; written last.

Folders appear whole or not at all.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from ..vocabulary import STRATEGIES, Stat
from .exr import read_exr, read_rgb, write_exr, write_rgb

IMAGE, VARIANCE, WEIGHTS, HISTORY, STATS = ("image.exr", "variance.exr", "weights.exr",
                                           "weights_history.npz", "stats.json")
V_EQ2, V_IMAGE = "Y", "image"          # the channels of variance.exr
STRATEGY_CHANNELS = STRATEGIES[3]      # weights.exr's channels, a prefix of these


@dataclass
class Result:
    """What a render produced, as written into its folder; arrays are per pixel, (H, W, ...)."""

    image: np.ndarray
    variance: np.ndarray
    variance_image: np.ndarray
    weights: np.ndarray
    history: np.ndarray
    strategies: tuple[str, ...]
    stats: dict = field(default_factory=dict)


def write(results: Sequence[Result], out_dirs: Sequence[str], extra_stats: dict | None = None) -> None:
    """Write each result into its folder; all folders appear, or none does.

    Every folder is written in a temporary sibling first; stats.json comes last.
    """
    temps = []
    try:
        for result, out_dir in zip(results, out_dirs, strict=True):
            parent = os.path.dirname(os.path.abspath(out_dir))
            os.makedirs(parent, exist_ok=True)
            tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(os.path.abspath(out_dir))}.partial-",
                                   dir=parent)
            temps.append(tmp)
            _write_folder(result, tmp, extra_stats)
        for tmp, out_dir in zip(temps, out_dirs):
            os.makedirs(out_dir, exist_ok=True)
            for name in sorted(os.listdir(tmp), key=lambda n: n == STATS):
                os.replace(os.path.join(tmp, name), os.path.join(out_dir, name))
    finally:
        for tmp in temps:
            shutil.rmtree(tmp, ignore_errors=True)


def _write_folder(result: Result, folder: str, extra_stats: dict | None) -> None:
    write_rgb(os.path.join(folder, IMAGE), result.image)
    write_exr(os.path.join(folder, VARIANCE), {V_EQ2: result.variance, V_IMAGE: result.variance_image})
    if result.strategies:
        write_exr(os.path.join(folder, WEIGHTS),
                  {name: result.weights[..., i] for i, name in enumerate(result.strategies)})
        np.savez_compressed(os.path.join(folder, HISTORY), weights=result.history,
                            strategies=np.array(result.strategies))
    with open(os.path.join(folder, STATS), "w", encoding="utf-8") as f:
        json.dump({**result.stats, **(extra_stats or {})}, f, indent=2, sort_keys=True)


@dataclass(frozen=True)
class Render:
    """One render folder, read lazily."""

    path: Path

    def _file(self, name: str) -> Path:
        return Path(self.path) / name

    @cached_property
    def stats(self) -> dict:
        return json.loads(self._file(STATS).read_text())

    @cached_property
    def image(self) -> np.ndarray:
        """(H, W, 3) mean radiance."""
        return read_rgb(self._file(IMAGE))

    @cached_property
    def _variances(self) -> dict[str, np.ndarray]:
        return {k: v.astype(np.float64) for k, v in read_exr(self._file(VARIANCE)).items()}

    @property
    def variance(self) -> np.ndarray:
        """(H, W) eq. 2's per-sample variance of the luminance, at a fixed primary hit."""
        return self._variances[V_EQ2]

    @property
    def variance_image(self) -> np.ndarray:
        """(H, W) the jittered image's per-sample variance of the luminance."""
        return self._variances[V_IMAGE]

    @cached_property
    def weights(self) -> np.ndarray | None:
        """(H, W, S) final weights in the order light, brdf[, uniform]; None without learning."""
        if not self._file(WEIGHTS).exists():
            return None
        channels = read_exr(self._file(WEIGHTS))
        return np.stack([channels[c] for c in STRATEGY_CHANNELS if c in channels], axis=-1)

    @cached_property
    def history(self) -> np.ndarray | None:
        """(K+1, H, W, S) weights before iteration 1 ... after iteration K; None without it."""
        if not self._file(HISTORY).exists():
            return None
        with np.load(self._file(HISTORY)) as data:
            return data["weights"]

    @property
    def spp(self) -> int:
        """Samples per pixel in the image (N, less the learning samples if they were left out)."""
        return int(self.stats[Stat.N_IMAGE])
