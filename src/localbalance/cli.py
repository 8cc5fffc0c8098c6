"""``localbalance``: render one configuration (``render``), a ground truth with Mitsuba's
``path`` (``groundtruth``), several series of one scene in one process (``batch``), or
time render folders against their reference side by side (``time``).

Bad input ends with one line on stderr naming the option and what it allows, exit
status 2, and nothing written.
"""

from __future__ import annotations

import argparse
import os
import sys

from . import backend
from . import defaults
from .defaults import W_MIN
from .files.scenes import SceneLoadError, load_scene, parse_resolution
from .learning.learners import LEARNERS
from .render_spec import RenderSpec
from .vocabulary import MODES, OBJECTIVES, PAPER_LEARNER, PAPER_OBJECTIVE, STRATEGIES, Stat, reference_weights

EXIT_USAGE = 2


class UsageError(Exception):
    """Bad input: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value}")
    return value


def non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {value}")
    return value


def resolution(text: str) -> tuple[int, int]:
    """``R`` (square) or ``WxH``, both positive."""
    try:
        return parse_resolution(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def iteration_list(text: str) -> tuple[int, ...]:
    """``K`` or ``K1,K2,...``: non-negative integers."""
    try:
        values = tuple(int(v) for v in text.split(","))
    except ValueError:
        values = ()
    if not values or min(values) < 0:
        raise argparse.ArgumentTypeError(f"must be K or K1,K2,... with non-negative integers, got {text!r}")
    return values


def weight_list(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be comma-separated numbers like 0.4,0.4,0.2, got {text!r}") from None


VARIANCES = ("Two variances of one sample's luminance are measured, as two samples share each camera ray: "
             "eq. 2's V at a fixed primary hit (stats.json `variance`, `efficiency_per_sample`, "
             "`efficiency_job_clock`; variance.exr channel Y), which the weights change and the "
             "supplemental reports, and the jittered image's, which adds the spread over the pixel's "
             "footprint (`variance_image`, `efficiency_image_per_sample`, `efficiency_image_job_clock`; "
             "channel image).")

# Library parameters (render.ConfigError.parameter) -> the options that set them
OPTIONS = {"strategies": "--strategies", "learning": "--learning", "iterations": "--iterations",
           "learn_spp": "--learn-spp", "spp": "--spp", "max_depth": "--max-depth", "learner": "--learner",
           "objective": "--objective", "stride": "--stride"}


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="Mitsuba scene file (XML)")
    p.add_argument("--out", required=True, help="output folder (created; files appear whole or not at all)")
    p.add_argument("--resolution", type=resolution, help="R or WxH: overrides the film size ($resx, $resy)")
    p.add_argument("--stride", type=positive_int, default=defaults.STRIDE,
                   help="S: render and measure only the lattice of the film's pixels at offset (S/2, S/2) of each "
                        "SxS block, each sampled over its own film pixel; every output is (W/S)x(H/S); S must "
                        "divide the film's width and height; 1 renders every pixel (default %(default)s)")
    p.add_argument("--max-depth", type=int, default=defaults.MAX_DEPTH,
                   help="longest path, Mitsuba's meaning: 1 emitters only, 2 direct lighting, -1 infinite "
                        "(default %(default)s)")
    p.add_argument("--seed", type=non_negative_int, default=defaults.SEED, help="random seed (default %(default)s)")
    p.add_argument("--variant", default=backend.VARIANTS[0], choices=backend.VARIANTS,
                   help="Mitsuba variant; auto: cuda_ad_rgb where a CUDA device is usable, else llvm_ad_rgb "
                        "(default %(default)s)")
    p.add_argument("--threads", type=positive_int, help="CPU threads for Dr.Jit (default: all cores)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="localbalance", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    r = sub.add_parser("render", help="learn per-pixel balance weights and render (docs/method.md §1-3)",
                       description="Learn the per-pixel MIS balance weights (by Newton steps, or another --learner), render, and write "
                                   "image.exr, variance.exr, weights.exr, weights_history.npz, stats.json. "
                                   + VARIANCES)
    _common(r)
    r.add_argument("--strategies", type=int, choices=tuple(STRATEGIES), default=defaults.STRATEGY_COUNT,
                   help="2: light + BRDF; 3: light + BRDF + uniform hemisphere (default %(default)s)")
    r.add_argument("--learning", choices=MODES, default=MODES[0],
                   help="none: fixed weights; direct: learn on direct lighting (Lu et al., Sbert et al.); "
                        "global: learn on the full integrand (the paper's method) (default %(default)s)")
    r.add_argument("--iterations", type=iteration_list, default="0",   # a string: argparse parses it
                   help="K, learning iterations; a list K1,K2,... renders each from one learning run, "
                        "into --out with {K} replaced by K (default %(default)s)")
    r.add_argument("--learn-spp", type=non_negative_int, default=0,
                   help="M, learning samples per pixel per iteration (default %(default)s)")
    start = r.add_mutually_exclusive_group()
    start.add_argument("--alpha0", type=float, help=f"starting BRDF weight, two strategies, in [{W_MIN:g}, "
                                                    f"{1 - W_MIN:g}] (default {reference_weights(2)[1]:g})")
    start.add_argument("--weights0", type=weight_list,
                       help=f"starting weights light,brdf[,uniform], each >= {W_MIN:g}, summing to 1 (default: equal)")
    r.add_argument("--spp", type=positive_int, default=defaults.SPP,
                   help=f"N, total samples per pixel, learning included; even and >= {defaults.MIN_SPP} (pairs "
                        "share a camera ray) (default %(default)s)")
    r.add_argument("--pixel-centres", action="store_true",
                   help="trace every camera sample through its pixel's centre (and the lens centre): an "
                        "aliased image whose variance is eq. 2's at one primary hit per pixel")
    r.add_argument("--exclude-learning-samples", action="store_true",
                   help="leave the learning samples out of the image (they still count in N and T)")
    r.add_argument("--learner", choices=tuple(LEARNERS), default=PAPER_LEARNER, metavar="NAME",
                   help=f"how the weights follow from the learning samples (default {PAPER_LEARNER}): " + "; ".join(
                       f"{name}: {spec.summary}" for name, spec in LEARNERS.items()))
    r.add_argument("--objective", choices=OBJECTIVES, default=PAPER_OBJECTIVE,
                   help="what the learner minimises: variance, V (the paper's), or efficiency, each pixel's share "
                        "of the image's V times its rays per sample, mean(c) V + mean(V) c(w), c(w) the sum of "
                        f"w_s c_s (default {PAPER_OBJECTIVE})")

    g = sub.add_parser("groundtruth", help="Mitsuba's path integrator, with per-pixel variance",
                       description="Render with Mitsuba's own path integrator; write image.exr, variance.exr, "
                                   "stats.json. " + VARIANCES)
    _common(g)
    g.add_argument("--spp", type=positive_int, default=defaults.GROUNDTRUTH_SPP,
                   help=f"samples per pixel, even and >= {defaults.MIN_SPP} (default %(default)s)")
    _batch_parser(sub)

    t = sub.add_parser("time", help="time render folders' configurations against a reference, side by side",
                       description="Re-run the configuration of every render folder (from its stats.json) and of "
                                   "the reference REF_DIR in one process, interleaved over R rounds after a warm-up "
                                   "round, and write each folder's whole-run time T (learning included) as the "
                                   "median over the rounds of T / T_ref, with its standard error, to a JSON file.")
    t.add_argument("reference", metavar="REF_DIR", help="the reference's render folder (fixed weights)")
    t.add_argument("folders", metavar="DIR", nargs="+",
                   help="render folders of the same scene, film, N, max depth and variant")
    t.add_argument("--rounds", type=int, required=True, help="R, timed rounds (at least 2)")
    t.add_argument("--max-rounds", type=int,
                   help="go on after R rounds, two at a time, up to this many, until --target-se is met")
    t.add_argument("--target-se", type=float,
                   help="the relative standard error every folder's ratio is taken to (with --max-rounds)")
    t.add_argument("--out", required=True, help="the JSON file (written whole or not at all)")
    t.add_argument("--render-spp", type=positive_int, default=defaults.TIMING_RENDER_SPP,
                   help="most render samples per pixel timed; the render's time is scaled to its "
                        f"N - K*M samples (default {defaults.TIMING_RENDER_SPP})")
    t.add_argument("--threads", type=positive_int, help="CPU threads for Dr.Jit (default: all cores)")
    return parser


def _configuration(spec: RenderSpec, seed: int):
    """The library's Configuration of one render (its largest K)."""
    from .method.run import Configuration

    weights0 = spec.weights0
    if spec.alpha0 is not None:
        if spec.strategies != 2:
            raise UsageError("--alpha0: only with --strategies 2; use --weights0 light,brdf,uniform")
        weights0 = (1 - spec.alpha0, spec.alpha0)
    return Configuration(strategies=spec.strategies, learning=spec.learning, iterations=max(spec.iterations),
                         learn_spp=spec.learn_spp, weights0=weights0, spp=spec.spp, max_depth=spec.max_depth,
                         seed=seed, learning_in_image=not spec.exclude_learning_samples,
                         pixel_jitter=not spec.pixel_centres, learner=spec.learner, objective=spec.objective,
                         stride=spec.stride)


def _option(spec: RenderSpec | None, parameter: str) -> str:
    """The option that sets a library parameter."""
    if parameter == "weights0" and spec is not None:
        return "--alpha0" if spec.alpha0 is not None else "--weights0"
    return OPTIONS.get(parameter, parameter)


def _out_dirs(out: str, iterations: tuple[int, ...]) -> list[str]:
    """One folder per K of ``iterations``: ``out`` with {K} replaced (a single K needs no {K})."""
    ks = sorted(set(iterations))
    if len(ks) > 1 and "{K}" not in out:
        raise UsageError(f"--out: with several --iterations ({','.join(map(str, ks))}) it must contain {{K}}, "
                         f"got {out!r}")
    dirs = [out.replace("{K}", str(k)) for k in ks]
    from .files.outputs import check_targets

    try:
        check_targets(dirs)
    except ValueError as e:
        raise UsageError(f"--out: {e}") from None
    return dirs


def _time(args) -> None:
    """`localbalance time`: the JSON of method.timing, written whole."""
    import json

    from .files.atomic import write_text
    from .method.timing import TimingError, time_folders

    try:
        report = time_folders(args.reference, args.folders, args.rounds, args.render_spp, args.threads,
                              max_rounds=args.max_rounds, target_se=args.target_se)
    except TimingError as e:
        raise UsageError(str(e)) from None
    write_text(args.out, json.dumps(report, indent=2) + "\n")


def _main(argv) -> None:
    args = build_parser().parse_args(argv)
    if args.command == "time":
        return _time(args)
    if args.command == "batch":
        return _batch(args)
    spec = RenderSpec.of_namespace(args) if args.command == "render" else None
    out_dirs = _out_dirs(args.out, spec.iterations if spec is not None else (0,))
    try:
        variant = backend.set_variant(args.variant)
    except backend.BackendError as e:
        raise UsageError(str(e)) from None
    from .files import outputs
    from .method.run import ConfigError, groundtruth, run_series, versions

    try:
        config = _configuration(spec, args.seed) if spec is not None else None
        if config is not None:
            config.validate()
        scene = load_scene(args.scene, args.resolution)
        if args.threads is not None:   # after loading: see backend.set_threads
            backend.set_threads(args.threads)
        if config is not None:
            results = run_series(scene, config, spec.iterations)
        else:
            results = [groundtruth(scene, args.spp, args.max_depth, args.seed, stride=args.stride)]
    except ConfigError as e:
        raise UsageError(f"{_option(spec, e.parameter)}: {e.message}") from None
    except SceneLoadError as e:
        raise UsageError(str(e)) from None
    outputs.write(results, out_dirs, {**versions(), Stat.VARIANT: variant, Stat.SCENE: os.path.abspath(args.scene)})


# ----------------------------------------------------------------------- batch

def _batch_parser(sub) -> None:
    b = sub.add_parser("batch", help="several series of one scene and seed in one process",
                       description="Render several series of one scene and seed, each as `localbalance render` "
                                   "would, in one process: the scene loads once per film size and the kernels "
                                   "compile once. Every folder is what that render writes (but its clocks), and "
                                   "all of them appear, or none does.")
    b.add_argument("scene", help="Mitsuba scene file (XML)")
    b.add_argument("--series", nargs=2, action="append", required=True, metavar=("OUT", "SPEC"),
                   help="one series: its --out, and its render options as a JSON object of "
                        "localbalance.render_spec.RenderSpec (the pipeline's plan writes them); repeat it")
    b.add_argument("--seed", type=non_negative_int, default=0, help="random seed of every series (default 0)")
    b.add_argument("--variant", default="auto", choices=backend.VARIANTS,
                   help="Mitsuba variant; auto: cuda_ad_rgb where a CUDA device is usable, else llvm_ad_rgb")
    b.add_argument("--threads", type=positive_int, help="CPU threads for Dr.Jit (default: all cores)")


def _batch(args) -> None:
    """`localbalance batch`: every series validated before any renders, all written at the end."""
    try:
        variant = backend.set_variant(args.variant)
    except backend.BackendError as e:
        raise UsageError(str(e)) from None
    from .files import outputs
    from .method.batch import Series, SeriesError, run_batch
    from .method.run import ConfigError, versions

    def in_series(i, message):
        return UsageError(f"--series {i + 1} ({args.series[i][0]}): {message}")

    specs, series, out_dirs = [], [], []
    for i, (out, text) in enumerate(args.series):
        try:
            spec = RenderSpec.from_json(text)
            out_dirs += _out_dirs(out, spec.iterations)
            config = _configuration(spec, args.seed)
            config.validate()
        except ValueError as e:   # ConfigError is one
            raise in_series(i, f"{_option(spec, e.parameter)}: {e.message}" if isinstance(e, ConfigError)
                            else f"SPEC: {e}") from None
        except UsageError as e:
            raise in_series(i, e) from None
        specs.append(spec)
        series.append(Series(config, spec.iterations, spec.resolution))

    def load(size):
        try:
            return load_scene(args.scene, size)
        except SceneLoadError as e:
            raise UsageError(str(e)) from None

    def loaded():
        if args.threads is not None:   # after loading: see backend.set_threads
            backend.set_threads(args.threads)

    try:
        results = run_batch(load, series, loaded=loaded)
    except SeriesError as e:
        raise in_series(e.index, f"{_option(specs[e.index], e.error.parameter)}: {e.error.message}") from None
    outputs.write([r for rs in results for r in rs], out_dirs,
                  {**versions(), Stat.VARIANT: variant, Stat.SCENE: os.path.abspath(args.scene)})


def main(argv=None) -> int:
    try:
        _main(sys.argv[1:] if argv is None else argv)
    except UsageError as e:
        print(f"localbalance: {e}" if not str(e).startswith("localbalance") else str(e), file=sys.stderr)
        return EXIT_USAGE
    return 0


if __name__ == "__main__":
    sys.exit(main())
