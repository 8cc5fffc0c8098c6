"""The supplemental's figures (and fig11–fig15 beyond it), drawn with matplotlib.

Each function takes already measured numbers (rows of the figure's table, see
``tables.read_table``) and render folders (``outputs.RenderFolder``), returns a
``matplotlib.figure.Figure``, and ``save`` writes it as PDF and PNG, atomically.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from ..files.atomic import atomic_path  # noqa: E402
from ..files.materials import MATERIAL_IDS  # noqa: E402
from ..files.matid import colour_id_map  # noqa: E402
from ..measure.analysis import RenderFolder, efficiency_map, mean_weights  # noqa: E402
from ..vocabulary import LEARNED_MODES as MODES  # noqa: E402
from ..vocabulary import OBJECTIVES, PAPER_LEARNER, PAPER_OBJECTIVE, Row, Stat  # noqa: E402
from .colormap import CLAMP, alpha_to_rgb, simplex, weights_to_rgb  # noqa: E402
from .tonemap import tonemap  # noqa: E402

MODE_TITLES = {"direct": "direct learning [LPG13, SHSK19]", "global": "global learning (ours)"}
DPI = 150


def save(fig: plt.Figure, *paths: str | os.PathLike) -> None:
    """Write the figure to each path (format from its extension), each atomically."""
    for path in paths:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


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


def _imshow(ax: plt.Axes, image: np.ndarray, **kw) -> None:
    ax.imshow(image, interpolation="nearest", **kw)
    ax.set_xticks([])
    ax.set_yticks([])


def _by_name(rows: Sequence[dict], scene: str | None = None) -> dict[str, dict]:
    return {r[Row.NAME]: r for r in rows if scene is None or r[Row.SCENE] == scene}


def scenes_figure(scenes: Sequence[str], material_ids: Sequence[np.ndarray],
                  direct: Sequence[RenderFolder], full: Sequence[RenderFolder],
                  exposure: Mapping[str, float]) -> plt.Figure:
    """Fig. 1: per scene (columns) the material map (labelled with Table 1's ids, in
    the scenes' own palette), direct and global illumination."""
    fig, axes = plt.subplots(3, len(scenes), figsize=(3 * len(scenes), 9), squeeze=False)
    for col, scene in enumerate(scenes):
        ids = material_ids[col]
        _imshow(axes[0, col], colour_id_map(ids))
        for k in np.unique(ids[ids >= 0]):
            y, x = np.argwhere(ids == k).mean(axis=0)
            axes[0, col].text(x, y, MATERIAL_IDS[k], ha="center", va="center", fontsize=7,
                              bbox={"boxstyle": "round", "fc": "white", "alpha": 0.7, "lw": 0})
        _imshow(axes[1, col], tonemap(direct[col].image, exposure[scene]))
        _imshow(axes[2, col], tonemap(full[col].image, exposure[scene]))
        axes[0, col].set_title(scene)
        axes[2, col].set_xlabel(lattice(full[col]), fontsize=8)
    for row, title in enumerate(("materials (Table 1)", "direct illumination",
                                 "global illumination")):
        axes[row, 0].set_ylabel(title)
    fig.tight_layout()
    return fig


def colormap_figure(n: int = 301) -> plt.Figure:
    """Fig. 5: the colour map of three weights (triangle) and of two (the bar α)."""
    fig, (tri, bar) = plt.subplots(1, 2, figsize=(9, 4), gridspec_kw={"width_ratios": [3, 2]})
    w, inside = simplex(n)
    rgba = np.concatenate([weights_to_rgb(w), inside[..., None].astype(float)], axis=-1)
    h = np.sqrt(3) / 2
    tri.imshow(rgba, origin="lower", extent=(0, 1, 0, h), interpolation="bilinear")
    corners = np.array([[0, 0], [1, 0], [0.5, h]])
    for i in range(3):  # the strip where weight i < CLAMP: between corner edge and a parallel
        others = [corners[j] for j in range(3) if j != i]
        inner = [o + CLAMP * (corners[i] - o) for o in others]
        tri.add_patch(Polygon([*others, *inner[::-1]], fill=False, hatch="///", lw=0,
                              color="0.3"))
    tri.add_patch(Polygon(corners, fill=False, lw=1, color="k"))
    for (x, y), text, va in zip(corners, ("light", "BRDF", "uniform"), ("top", "top", "bottom")):
        tri.text(x, y + (0.03 if va == "bottom" else -0.03), text, ha="center", va=va)
    tri.set_title("three strategies")
    tri.set_xlim(-0.1, 1.1)
    tri.set_ylim(-0.1, h + 0.1)
    tri.set_aspect("equal")
    tri.axis("off")

    alpha = np.linspace(0, 1, n)
    bar.imshow(alpha_to_rgb(alpha)[None], extent=(0, 1, 0, 0.15), aspect="auto")
    for x0 in (0.0, 1.0 - CLAMP):
        bar.add_patch(Rectangle((x0, 0), CLAMP, 0.15, fill=False, hatch="///", lw=0, color="0.3"))
    bar.set_xlim(0, 1)
    bar.set_ylim(0, 0.15)
    bar.set_yticks([])
    bar.set_xticks([0, CLAMP, 0.5, 1 - CLAMP, 1])
    bar.set_xlabel("α (BRDF weight): light ← → BRDF")
    bar.set_title("two strategies (the light–BRDF edge)")
    bar.set_box_aspect(0.25)
    fig.tight_layout()
    return fig


def _percent(row: dict, key: str) -> tuple[float, float]:
    """100 × a row's mean of ``key`` and its standard error over seeds (NaN for one seed:
    no band, no error bar, no ± is drawn, never one of 0)."""
    se = row[key + Row.SE]
    return 100 * row[key], np.nan if se is None else 100 * se


def _pm(se: float) -> str:
    """`` ± se`` where a row has a standard error, else nothing."""
    return f" ± {se:.1f}" if np.isfinite(se) else ""


def curves_figure(rows: Sequence[dict], scene: str) -> plt.Figure:
    """Figs. 2–4: ε_rel per iteration K for each M, (a) direct and (b) global learning.

    V is eq. 2's; the point at K = 0 is the reference (balance heuristic, ε_rel = 100 %).
    Solid: timed, ε = 1/(V·T), ε_rel per sample over the time ratio T/T_ref of the timing
    stage; dotted: per sample, 1/(V·N). Bands: ± one standard error (over the seeds, and
    of the time ratio), where there are several seeds.
    """
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    learned = [r for r in rows if r[Row.LEARNING] in MODES]
    counts = sorted({r[Row.M] for r in learned})
    for ax, mode, tag in zip(axes, MODES, "ab"):
        for M in counts:
            pts = sorted((r for r in learned if r[Row.LEARNING] == mode and r[Row.M] == M),
                         key=lambda r: r[Row.K])
            k = np.array([0] + [r[Row.K] for r in pts])
            seeds = min(r[Row.SEEDS] for r in pts)
            color = None
            for key, ls in ((Row.EPSILON_REL, "-"), (Row.EPSILON_REL_PER_SAMPLE, ":")):
                mean, se = (np.array(v) for v in zip((100.0, 0.0), *(_percent(r, key) for r in pts)))
                line, = ax.plot(k, mean, ls=ls, marker="o" if ls == "-" else None, color=color,
                                label=f"M = {M} ({seeds} seed{'s' if seeds > 1 else ''})"
                                if ls == "-" else None)
                color = line.get_color()
                ax.fill_between(k, mean - se, mean + se, color=color, alpha=0.15, lw=0)
        ax.axhline(100, color="0.5", lw=0.8, ls="--")
        ax.set_title(f"({tag}) {MODE_TITLES[mode]}")
        ax.set_xlabel("iterations K")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(f"{scene}: relative efficiency ε_rel (%), eq. 2's V")
    axes[1].legend(title="learning samples (solid: timed, dotted: per sample)", fontsize=8)
    fig.tight_layout()
    return fig


def _caption(row: dict, reference: bool) -> str:
    if reference:
        return f"V: {row[Row.V]:.3g}\nT_job: {row[Row.T_JOB_CLOCK]:.2f} s"
    mean, se = _percent(row, Row.EPSILON_REL)
    per_sample, ps_se = _percent(row, Row.EPSILON_REL_PER_SAMPLE)
    return (f"ε_rel = {mean:.1f}{_pm(se)} % (timed)\n"
            f"{per_sample:.1f}{_pm(ps_se)} % per sample\n"
            f"V: {row[Row.V]:.3g}, T/T_ref: {row[Row.TIME_RATIO]:.3f}")


def _weights_inset(ax: plt.Axes, weights: np.ndarray) -> None:
    inset = ax.inset_axes((0.62, 0.0, 0.38, 0.38))
    _imshow(inset, weights_to_rgb(weights))
    for side in inset.spines.values():
        side.set_edgecolor("white")


def comparison_figure(rows: Sequence[dict], renders: Mapping[str, RenderFolder], reference: str,
                      exposure: float, title: str) -> plt.Figure:
    """Figs. 6–10: the reference, then one column per shown K and one row per learning
    mode; each image with its weight-map inset and its ε_rel (timed and per sample), V and
    time ratio underneath (the reference: V and its job's own clock)."""
    table = _by_name(rows)
    learned = [r for r in rows if r[Row.LEARNING] in MODES]
    modes = [m for m in MODES if any(r[Row.LEARNING] == m for r in learned)]
    ks = sorted({r[Row.K] for r in learned})
    fig, axes = plt.subplots(len(modes), len(ks) + 1, figsize=(2.6 * (len(ks) + 1),
                             3.3 * len(modes)), squeeze=False)
    ref = table[reference]
    _imshow(axes[0, 0], tonemap(renders[reference].image, exposure))
    axes[0, 0].set_title("reference (equal weights)", fontsize=9)
    axes[0, 0].set_xlabel(_caption(ref, reference=True), fontsize=8)
    for ax in axes[1:, 0]:
        ax.axis("off")
    for i, mode in enumerate(modes):
        for j, k in enumerate(ks, start=1):
            row = next(r for r in learned if r[Row.LEARNING] == mode and r[Row.K] == k)
            render = renders[row[Row.NAME]]
            _imshow(axes[i, j], tonemap(render.image, exposure))
            if render.weights is not None:
                _weights_inset(axes[i, j], render.weights)
            axes[i, j].set_xlabel(_caption(row, reference=False), fontsize=8)
            if i == 0:
                axes[i, j].set_title(f"{k} iteration{'s' if k > 1 else ''}", fontsize=9)
        axes[i, 1].set_ylabel(MODE_TITLES[mode], fontsize=9)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def convergence_figure(rows: Sequence[dict], histories: Mapping[float, np.ndarray],
                       mask: np.ndarray | None) -> plt.Figure:
    """Fig. 11: from each α₀, the mean BRDF weight per iteration and ε_rel per sample per K."""
    fig, (wax, eax) = plt.subplots(1, 2, figsize=(10, 4))
    learned = [r for r in rows if r[Row.LEARNING] == "global"]
    for a0, history in sorted(histories.items()):
        line, = wax.plot(mean_weights(history, mask)[:, 1], marker=".", label=f"α₀ = {a0:g}")
        pts = sorted((r[Row.K], r[Row.EPSILON_REL_PER_SAMPLE]) for r in learned if r[Row.ALPHA0] == a0)
        k, e = zip(*pts)
        eax.plot(k, 100 * np.array(e), marker="o", color=line.get_color())
    wax.set_xlabel("iteration")
    wax.set_ylabel("mean α (BRDF weight)")
    wax.set_ylim(0, 1)
    eax.set_xlabel("iterations K")
    eax.set_ylabel("relative efficiency ε_rel per sample (%)")
    eax.axhline(100, color="0.5", lw=0.8, ls="--")
    for ax in (wax, eax):
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    wax.legend()
    fig.tight_layout()
    return fig


def convergence_gif(histories: Mapping[float, np.ndarray], path: str | os.PathLike,
                    scale: int = 4, frame_ms: int = 400) -> None:
    """The weight maps of every α₀ side by side, one frame per iteration (animated GIF)."""
    from PIL import Image

    steps = max(h.shape[0] for h in histories.values())
    frames = []
    for n in range(steps):
        tiles = [weights_to_rgb(h[min(n, h.shape[0] - 1)]) for _, h in sorted(histories.items())]
        gap = np.ones((tiles[0].shape[0], 2, 3))
        strip = np.concatenate([x for t in tiles for x in (t, gap)][:-1], axis=1)
        strip = np.repeat(np.repeat(strip, scale, axis=0), scale, axis=1)
        frames.append(Image.fromarray((255 * strip).astype(np.uint8)))
    with atomic_path(path) as tmp:
        frames[0].save(tmp, save_all=True, append_images=frames[1:], duration=frame_ms, loop=0)


def maps_figure(scenes: Sequence[str], rows: Sequence[dict], renders: Mapping[tuple, RenderFolder],
                references: Mapping[str, str]) -> plt.Figure:
    """Fig. 12: per scene, the per-pixel ε_rel per sample of direct and global learning
    (log scale)."""
    fig, axes = plt.subplots(len(scenes), 2, figsize=(7, 3.2 * len(scenes)), squeeze=False)
    norm = LogNorm(0.25, 4.0)
    for i, scene in enumerate(scenes):
        reference = renders[scene, references[scene]]
        for j, mode in enumerate(MODES):
            row = next(r for r in rows if r[Row.SCENE] == scene and r[Row.LEARNING] == mode)
            eff = efficiency_map(renders[scene, row[Row.NAME]], reference)
            im = axes[i, j].imshow(eff, cmap="RdBu", norm=norm, interpolation="nearest")
            axes[i, j].set_xticks([])
            axes[i, j].set_yticks([])
            axes[i, j].set_xlabel(f"{row[Row.NAME]}:\nε_rel per sample = "
                                  f"{100 * row[Row.EPSILON_REL_PER_SAMPLE]:.1f} %", fontsize=8)
            if i == 0:
                axes[i, j].set_title(MODE_TITLES[mode], fontsize=9)
        axes[i, 0].set_ylabel(scene)
    fig.suptitle(f"each map: {sources(reference, rows[0])}".replace("; ", ";\n"), fontsize=9)
    bar = fig.colorbar(im, ax=axes, label="per-pixel ε_rel per sample over the reference (eq. 2's V)", shrink=0.6)
    bar.set_ticks([0.25, 0.5, 1, 2, 4], labels=["¼×", "½×", "1×", "2×", "4×"])
    bar.minorticks_off()
    return fig


def decomposition_figure(rows: Sequence[dict], references: Mapping[str, RenderFolder],
                         films: Mapping[str, Sequence[str]]) -> plt.Figure:
    """Fig. 14: per scene, where the jittered image's variance exceeds eq. 2's (the share of
    the footprint term in the reference's image variance), both variances of the reference,
    ε_rel per sample of both learning modes under both definitions of V (the renders of the
    N and film of ``references``, the first reference row of each scene); and for the
    scenes of ``films`` (render names per scene),
    ε_rel per sample of both modes against the film resolution, every film rendered on the
    same lattice, each against the reference of its own film."""
    scenes = list(references)
    studied = any(films.get(s) for s in scenes)
    fig, axes = plt.subplots(len(scenes), 3 + studied, figsize=(12 + 4 * studied, 3.2 * len(scenes)),
                             squeeze=False, gridspec_kw={"width_ratios": [1, 1, 2] + [1.5] * studied})
    for i, scene in enumerate(scenes):
        ref = references[scene]
        with np.errstate(divide="ignore", invalid="ignore"):
            share = 1.0 - ref.variance / ref.variance_image
        im = axes[i, 0].imshow(np.where(ref.variance_image > 0, share, np.nan), cmap="magma",
                               vmin=0, vmax=1, interpolation="nearest")
        axes[i, 0].set_xticks([])
        axes[i, 0].set_yticks([])
        axes[i, 0].set_ylabel(scene)
        fig.colorbar(im, ax=axes[i, 0], shrink=0.8, label="footprint share")
        axes[i, 0].set_xlabel(lattice(ref), fontsize=8)

        table = _by_name(rows, scene)
        row = next(r for r in rows if r[Row.SCENE] == scene and r[Row.REFERENCE])  # the first: the budget's
        bars = axes[i, 1].bar(["eq. 2\n(fixed x)", "image\n(jittered)"], [row[Row.V], row[Row.V_IMAGE]],
                              color=["tab:blue", "tab:orange"])
        axes[i, 1].bar_label(bars, fmt="%.3g", fontsize=8)
        axes[i, 1].set_ylabel("V of the reference (α = 0.5)")

        ax = axes[i, 2]
        learned = sorted((r for r in rows if r[Row.SCENE] == scene and not r[Row.REFERENCE]
                          and (r[Row.N], r[Row.FILM]) == (row[Row.N], row[Row.FILM])),
                         key=lambda r: (r[Row.LEARNING], r[Row.K]))
        labels = [f"{r[Row.LEARNING][0]}{r[Row.K]}" for r in learned]
        x = np.arange(len(learned))
        for offset, key, name in ((-0.2, Row.EPSILON_REL_PER_SAMPLE, "eq. 2's V"),
                                  (0.2, Row.EPSILON_REL_IMAGE_PER_SAMPLE, "image V")):
            mean, se = zip(*(_percent(r, key) for r in learned))
            ax.bar(x + offset, mean, 0.4, yerr=se, label=name, capsize=2)
        ax.axhline(100, color="0.5", lw=0.8, ls="--")
        ax.set_xticks(x, labels)
        ax.set_ylabel("ε_rel per sample (%)")
        ax.set_xlabel("learning (d: direct, g: global) and iterations K")
        if studied:
            _films_panel(axes[i, 3], [table[n] for n in films.get(scene, ())])
        if i == 0:
            ax.legend(fontsize=8)
            axes[i, 0].set_title("1 − V_eq.2 / V_image, per pixel", fontsize=9)
            axes[i, 2].set_title("what the definition of V does to ε_rel", fontsize=9)
            if studied:
                axes[i, 3].set_title("ε_rel per sample against the film, on one lattice", fontsize=9)
    fig.tight_layout()
    return fig


def _films_panel(ax: plt.Axes, rows: Sequence[dict]) -> None:
    """ε_rel per sample (eq. 2's V) of both learning modes against the film's width."""
    if not rows:
        ax.axis("off")
        return
    for mode in MODES:
        pts = sorted((r for r in rows if r[Row.LEARNING] == mode), key=lambda r: r[Row.FILM])
        film = np.array([r[Row.FILM] for r in pts])
        mean, se = (np.array(v) for v in zip(*(_percent(r, Row.EPSILON_REL_PER_SAMPLE) for r in pts)))
        ax.errorbar(film, mean, yerr=se, marker="o", capsize=2, label=MODE_TITLES[mode])
    r = rows[0]
    ax.axhline(100, color="0.5", lw=0.8, ls="--")
    ax.set_xscale("log", base=2)
    ax.set_xticks(sorted({r[Row.FILM] for r in rows}), [f"{f}²" for f in sorted({r[Row.FILM] for r in rows})])
    ax.minorticks_off()
    lattice = r[Row.FILM] // r[Row.STRIDE]
    ax.set_xlabel(f"film, rendered on a {lattice}² lattice (M = {r[Row.M]}, K = {r[Row.K]}, N = {r[Row.N]})")
    ax.set_ylabel("ε_rel per sample (%)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)


def learners_figure(rows: Sequence[dict], renders: Mapping[tuple, RenderFolder], ceilings: Mapping[str, str]
                    ) -> plt.Figure:
    """Fig. 15: per scene, (a) ε_rel per sample of each learner's weights alone (eq. 2's V,
    the learning samples left out) per K, solid at the largest M and dashed at the
    smallest, against the converged ceiling (the render ``ceilings[scene]`` names, a
    line); (b) timed ε_rel of one learner's efficiency objective against its variance
    objective; (c, d) the weight maps of Newton and of the best other learner at the
    largest M and K. Bands and bars: ± one standard error over the seeds (and of the time
    ratio, timed)."""
    scenes = list(dict.fromkeys(r[Row.SCENE] for r in rows))
    fig, axes = plt.subplots(len(scenes), 4, figsize=(16, 3.4 * len(scenes)), squeeze=False,
                             gridspec_kw={"width_ratios": [2, 1.2, 1, 1]})
    variance, efficiency = PAPER_OBJECTIVE, next(o for o in OBJECTIVES if o != PAPER_OBJECTIVE)
    for i, scene in enumerate(scenes):
        table = _by_name(rows, scene)
        if ceilings[scene] not in table:
            raise ValueError(f"learners' figure: the table has no row of {scene}'s ceiling {ceilings[scene]}")
        ceiling = table[ceilings[scene]]
        compared = [r for r in table.values() if not r[Row.REFERENCE] and r is not ceiling]
        by_variance = [r for r in compared if r[Row.OBJECTIVE] == variance]
        counts = sorted({r[Row.M] for r in by_variance})
        K_max = max(r[Row.K] for r in by_variance)

        # ------------------- (a) every learner's weights against the ceiling
        ax = axes[i, 0]
        learners = list(dict.fromkeys(r[Row.LEARNER] for r in by_variance))
        colors = dict(zip(learners, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
        for learner in learners:
            for M, ls in zip(counts, (":", "--", "-")[-len(counts):]):
                pts = sorted((r for r in by_variance if r[Row.LEARNER] == learner and r[Row.M] == M),
                             key=lambda r: r[Row.K])
                k = np.array([r[Row.K] for r in pts])
                mean, se = (np.array(v) for v in zip(*(_percent(r, Row.EPSILON_REL_WEIGHTS) for r in pts)))
                ax.plot(k, mean, ls=ls, marker="o", ms=3, color=colors[learner],
                        label=f"{learner}, M = {M}")
                ax.fill_between(k, mean - se, mean + se, color=colors[learner], alpha=0.12, lw=0)
        top, top_se = _percent(ceiling, Row.EPSILON_REL_WEIGHTS)
        ax.axhline(top, color="k", lw=1.2, label=f"ceiling: {ceiling[Row.LEARNER]}, M = {ceiling[Row.M]}, "
                                                f"K = {ceiling[Row.K]}")
        if np.isfinite(top_se):
            ax.axhspan(top - top_se, top + top_se, color="k", alpha=0.1, lw=0)
        ax.axhline(100, color="0.5", lw=0.8, ls="--")
        ax.set_ylabel(f"{scene}, {ceiling[Row.STRATEGIES]} strategies\nε_rel per sample, weights alone (%)")
        ax.set_xlabel("iterations K")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)

        # ------------------- (b) the efficiency objective against the variance objective, timed
        ax = axes[i, 1]
        efficient = sorted((r for r in compared if r[Row.OBJECTIVE] == efficiency), key=lambda r: r[Row.K])
        if efficient:
            learner, M = efficient[0][Row.LEARNER], efficient[0][Row.M]
            x = np.arange(len(efficient))
            for offset, objective in ((-0.2, variance), (0.2, efficiency)):
                pts = [next(r for r in compared if r[Row.LEARNER] == learner and r[Row.M] == M and
                            r[Row.OBJECTIVE] == objective and r[Row.K] == e[Row.K]) for e in efficient]
                mean, se = zip(*(_percent(r, Row.EPSILON_REL) for r in pts))
                ax.bar(x + offset, mean, 0.4, yerr=se, capsize=2, label=f"--objective {objective}")
            ax.axhline(100, color="0.5", lw=0.8, ls="--")
            ax.set_xticks(x, [f"K = {r[Row.K]}" for r in efficient])
            ax.set_ylabel("timed ε_rel = ε_rel per sample / (T/T_ref) (%)")
            ax.set_title(f"{learner}, M = {M}", fontsize=9)

        # ------------------- (c, d) Newton's weights and the best other learner's
        final = [r for r in by_variance if r[Row.M] == counts[-1] and r[Row.K] == K_max]
        newton = next(r for r in final if r[Row.LEARNER] == PAPER_LEARNER)
        best = max((r for r in final if r[Row.LEARNER] != PAPER_LEARNER), key=lambda r: r[Row.EPSILON_REL_WEIGHTS],
                   default=newton)
        for ax, row in zip(axes[i, 2:], (newton, best)):
            picture = renders[scene, row[Row.NAME]]
            _imshow(ax, weights_to_rgb(picture.weights))
            ax.set_title(f"{row[Row.LEARNER]}, M = {row[Row.M]}, K = {K_max}", fontsize=9)
            ax.set_xlabel(f"ε_rel (weights) = {100 * row[Row.EPSILON_REL_WEIGHTS]:.1f} % (N = {row[Row.N]})",
                          fontsize=8)
            note = sources(picture, row, spp=False)
        if i == 0:
            axes[i, 0].legend(fontsize=7, ncol=2)
            axes[i, 1].legend(fontsize=7)
            axes[i, 0].set_title("(a) the learners, fed the same samples", fontsize=9)
    fig.suptitle(f"(c, d) the weight maps: {note}", fontsize=10)
    fig.tight_layout()
    return fig
