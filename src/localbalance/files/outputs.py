"""The render folder, written and read in one place.

A folder of `localbalance render` or `groundtruth` holds:

- ``image.exr``: the RGB mean;
- ``variance.exr``: per-pixel per-sample variances of the luminance, channel ``Y`` for
  eq. 2's (at a fixed primary hit, what the weights change), ``image`` for the
  jittered image's (metrics.py says how both are measured) and, where the run has a
  final render, ``render`` for eq. 2's of that render alone (the learned weights');
- ``weights.exr``: the final weights, one channel per strategy (vocabulary.STRATEGIES);
- ``weights_history.npz``: ``weights`` (K+1, H, W, S), before and after every iteration;
- ``stats.json``: V, T, ε and the rest of ``method.run``'s measurements; written last.

Folders appear whole or not at all.
"""

from __future__ import annotations

import contextlib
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

FILES = IMAGE, VARIANCE, WEIGHTS, HISTORY, STATS = ("image.exr", "variance.exr", "weights.exr",
                                                   "weights_history.npz", "stats.json")
CHANNEL_V_EQ2, CHANNEL_V_IMAGE, CHANNEL_V_RENDER = "Y", "image", "render"   # the channels of variance.exr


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
    variance_render: np.ndarray | None = None   # eq. 2's of the final render alone; None: no final render


def check_targets(out_dirs: Sequence[str]) -> None:
    """ValueError naming the first folder that ``write`` may not fill: one named twice, or
    one that exists and holds anything but a render's files (an earlier render is replaced)."""
    seen = set()
    for out_dir in out_dirs:
        target = os.path.abspath(out_dir)
        if target in seen:
            raise ValueError(f"{out_dir!r} is named twice; allowed: one folder per render")
        seen.add(target)
        if not os.path.lexists(target):
            continue
        if os.path.islink(target) or not os.path.isdir(target):
            raise ValueError(f"{out_dir!r} exists and is not a folder; allowed: a new folder, an empty "
                             "one or an earlier render's")
        other = sorted(set(os.listdir(target)) - set(FILES))
        if other:
            raise ValueError(f"{out_dir!r} holds files other than a render's ({', '.join(other[:3])}"
                             f"{', ...' if len(other) > 3 else ''}); allowed: a new folder, an empty one "
                             "or an earlier render's")


def write(results: Sequence[Result], out_dirs: Sequence[str], extra_stats: dict | None = None) -> None:
    """Write each result into its folder; all folders appear, or none does.

    Every folder is written whole in a temporary sibling (stats.json last), then each is
    renamed into place, an earlier render there moved aside first. If anything fails, the
    folders placed are removed, the earlier renders put back, and the parent folders this
    call created removed: the disk is as before. (A process killed between two renames
    can still leave some of the folders.)
    """
    check_targets(out_dirs)
    staged, placed, created = [], [], []   # (temporary, target); [target, aside, renamed]; new parents
    try:
        for result, out_dir in zip(results, out_dirs, strict=True):
            target = os.path.abspath(out_dir)
            created += _make_parents(os.path.dirname(target))
            staged.append((_sibling(target, "partial"), target))
            _write_folder(result, staged[-1][0], extra_stats)
        for tmp, target in staged:
            aside = None
            if os.path.isdir(target):
                aside = _sibling(target, "previous")
                os.rename(target, aside)       # onto an empty folder: allowed
            placed.append([target, aside, False])
            os.rename(tmp, target)
            placed[-1][2] = True
    except BaseException:
        for target, aside, renamed in reversed(placed):
            if renamed:
                shutil.rmtree(target)
            if aside is not None:
                os.rename(aside, target)
        for tmp, _ in staged:
            shutil.rmtree(tmp, ignore_errors=True)
        for folder in reversed(created):
            with contextlib.suppress(OSError):
                os.rmdir(folder)               # only where empty
        raise
    for _, aside, _ in placed:
        if aside is not None:
            shutil.rmtree(aside)


def _sibling(target: str, what: str) -> str:
    """A new empty folder beside ``target``, hidden, named after it and ``what`` it holds."""
    return tempfile.mkdtemp(prefix=f".{os.path.basename(target)}.{what}-", dir=os.path.dirname(target))


def _make_parents(folder: str) -> list[str]:
    """Create ``folder`` and the missing folders above it; those created, outermost first."""
    missing = []
    while not os.path.isdir(folder):
        missing.append(folder)
        folder = os.path.dirname(folder)
    for path in reversed(missing):
        os.mkdir(path)
    return missing[::-1]


def _write_folder(result: Result, folder: str, extra_stats: dict | None) -> None:
    write_rgb(os.path.join(folder, IMAGE), result.image)
    channels = {CHANNEL_V_EQ2: result.variance, CHANNEL_V_IMAGE: result.variance_image}
    if result.variance_render is not None:
        channels[CHANNEL_V_RENDER] = result.variance_render
    write_exr(os.path.join(folder, VARIANCE), channels)
    if result.strategies:
        write_exr(os.path.join(folder, WEIGHTS),
                  {name: result.weights[..., i] for i, name in enumerate(result.strategies)})
        np.savez_compressed(os.path.join(folder, HISTORY), weights=result.history,
                            strategies=np.array(result.strategies))
    with open(os.path.join(folder, STATS), "w", encoding="utf-8") as f:
        json.dump({**result.stats, **(extra_stats or {})}, f, indent=2, sort_keys=True)


@dataclass(frozen=True)
class RenderFolder:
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
        return self._variances[CHANNEL_V_EQ2]

    @property
    def variance_image(self) -> np.ndarray:
        """(H, W) the jittered image's per-sample variance of the luminance."""
        return self._variances[CHANNEL_V_IMAGE]

    @property
    def variance_render(self) -> np.ndarray:
        """(H, W) eq. 2's per-sample variance of the final render alone (stats V_RENDER is
        its mean); KeyError naming the folder where the run had no final render."""
        if CHANNEL_V_RENDER not in self._variances:
            raise KeyError(f"{self._file(VARIANCE)} has no channel {CHANNEL_V_RENDER!r}: the run had no final "
                           "render of at least 4 samples")
        return self._variances[CHANNEL_V_RENDER]

    @cached_property
    def weights(self) -> np.ndarray | None:
        """(H, W, S) final weights in the order light, brdf[, uniform]; None without learning."""
        if not self._file(WEIGHTS).exists():
            return None
        channels = read_exr(self._file(WEIGHTS))
        names = STRATEGIES.get(len(channels))
        if names is None or set(channels) != set(names):
            raise ValueError(f"{self._file(WEIGHTS)}: channels {', '.join(sorted(channels))}; allowed: "
                             + " or ".join(", ".join(v) for v in STRATEGIES.values()))
        return np.stack([channels[c] for c in names], axis=-1)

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
