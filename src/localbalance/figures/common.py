"""What the kinds' drawings share: matplotlib (Agg), saving a figure as PDF and PNG, what
an image shows of its render's lattice, images without ticks, percent and ± of a table's
row, and reading a figure's table and render folders.

Only a plot job imports this module (the kinds import it where they draw): the DAG build
reads the kinds' modules and never loads matplotlib.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..files.atomic import atomic_path  # noqa: E402
from ..files.outputs import RenderFolder  # noqa: E402
from ..files.tables import read_table  # noqa: E402
from ..vocabulary import Row, Stat  # noqa: E402

MODE_TITLES = {"direct": "direct learning [LPG13, SHSK19]", "global": "global learning (ours)"}
DPI = 150


def save(fig: plt.Figure, *paths: str | os.PathLike) -> None:
    """Write the figure to each path (format from its extension), each atomically."""
    for path in paths:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def table(inputs) -> tuple[list[dict], dict]:
    """The rows of a figure's table (``inputs["table"]``) and its first reference row."""
    rows = read_table(inputs["table"])
    return rows, next(r for r in rows if r[Row.REFERENCE])


def render(shown: Mapping[str, str], row: dict) -> RenderFolder:
    """The folder of a table row's render; its log line names both (the pipeline's tests
    check that a picture and its numbers are one configuration)."""
    key = f"{row[Row.SCENE]}/{row[Row.NAME]}"
    print(f"draws {key} from {shown[key]}")
    return RenderFolder(shown[key])


def lattice(render: RenderFolder, stride: int | None = None) -> str:
    """What an image of the render shows: "a 32² lattice of a 512² film" (``stride``: what
    another lattice of the same film shows)."""
    W, H = render.stats[Stat.FILM_RESOLUTION]
    S = render.stats[Stat.STRIDE] if stride is None else stride
    film = f"{W}²" if W == H else f"{W}×{H}"
    lattice = f"{W // S}²" if W == H else f"{W // S}×{H // S}"
    return f"the whole {film} film" if S == 1 else f"a {lattice} lattice of a {film} film"


def sources(picture: RenderFolder, row: dict, spp: bool = True) -> str:
    """Which lattice each part of a figure shows: its pictures that of the render
    ``picture`` (one seed), its numbers that of the table row ``row`` (mean over its seeds;
    ``spp``: with the row's N)."""
    stats = picture.stats
    if int(row[Row.FILM]) != stats[Stat.FILM_RESOLUTION][0]:
        raise ValueError(f"the pictures' film {stats[Stat.FILM_RESOLUTION]} is not the numbers' ({row[Row.FILM]})")
    seeds = int(row[Row.SEEDS])
    return (f"pictures: {lattice(picture)}, seed {stats[Stat.SEED]}, N = {stats[Stat.N]}; "
            f"numbers: {lattice(picture, int(row[Row.STRIDE]))}{f', N = {row[Row.N]}' if spp else ''}, "
            f"mean over {seeds} seed{'s' if seeds > 1 else ''}")


def imshow(ax: plt.Axes, image: np.ndarray, **kw) -> None:
    """An image, pixel for pixel, without ticks."""
    ax.imshow(image, interpolation="nearest", **kw)
    ax.set_xticks([])
    ax.set_yticks([])


def by_name(rows: Sequence[dict], scene: str | None = None) -> dict[str, dict]:
    """The rows (of one scene) by render name."""
    return {r[Row.NAME]: r for r in rows if scene is None or r[Row.SCENE] == scene}


def percent(row: dict, key: str) -> tuple[float, float]:
    """100 × a row's mean of ``key`` and its standard error over seeds (NaN for one seed:
    no band, no error bar, no ± is drawn, never one of 0)."""
    se = row[key + Row.SE]
    return 100 * row[key], np.nan if se is None else 100 * se


def ceiling_line(ax: plt.Axes, row: dict, color: str, ls: str = "-") -> None:
    """A converged ceiling's ε_rel per sample of its final render (``row``) as a line across
    the axes, with its band of ± one standard error."""
    value, se = percent(row, Row.EPSILON_REL_WEIGHTS)
    ax.axhline(value, color=color, lw=1.2, ls=ls,
               label=f"ceiling: {row[Row.LEARNER]}, M = {row[Row.M]}, K = {row[Row.K]}")
    if np.isfinite(se):
        ax.axhspan(value - se, value + se, color=color, alpha=0.1, lw=0)


def per_iteration(ax: plt.Axes, ylabel: str) -> None:
    """Axes of ε_rel (%) per iteration K: the reference's 100 %, integer K, a grid."""
    from matplotlib.ticker import MaxNLocator

    ax.axhline(100, color="0.5", lw=0.8, ls="--")
    ax.set_ylabel(ylabel)
    ax.set_xlabel("iterations K")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(alpha=0.3)


def pm(se: float) -> str:
    """`` ± se`` where a row has a standard error, else nothing."""
    return f" ± {se:.1f}" if np.isfinite(se) else ""
