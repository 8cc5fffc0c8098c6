"""``localbalance``: render one configuration, or a ground truth with Mitsuba's ``path``.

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
from .vocabulary import MODES, OBJECTIVES, PAPER_LEARNER, PAPER_OBJECTIVE, STRATEGIES, reference_weights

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
             "eq. 2's V at a fixed primary hit (stats.json `variance`, `efficiency`, "
             "`efficiency_per_sample`; variance.exr channel Y), which the weights change and the "
             "supplemental reports, and the jittered image's, which adds the spread over the pixel's "
             "footprint (`variance_image`, `efficiency_image`, `efficiency_image_per_sample`; channel image).")

# Library parameters (render.ConfigError.parameter) -> the options that set them
OPTIONS = {"strategies": "--strategies", "learning": "--learning", "iterations": "--iterations",
           "learn_spp": "--learn-spp", "spp": "--spp", "max_depth": "--max-depth", "learner": "--learner",
           "objective": "--objective"}


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="Mitsuba scene file (XML)")
    p.add_argument("--out", required=True, help="output folder (created; files appear whole or not at all)")
    p.add_argument("--resolution", type=resolution, help="R or WxH: overrides the film size ($resx, $resy)")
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

    r = sub.add_parser("render", help="learn per-pixel balance weights and render (method.md §1-3)",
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
    return parser


def _configuration(args):
    from .method.run import Configuration

    weights0 = args.weights0
    if args.alpha0 is not None:
        if args.strategies != 2:
            raise UsageError("--alpha0: only with --strategies 2; use --weights0 light,brdf,uniform")
        weights0 = (1 - args.alpha0, args.alpha0)
    return Configuration(strategies=args.strategies, learning=args.learning, iterations=max(args.iterations),
                         learn_spp=args.learn_spp, weights0=weights0, spp=args.spp, max_depth=args.max_depth,
                         seed=args.seed, learning_in_image=not args.exclude_learning_samples,
                         pixel_jitter=not args.pixel_centres, learner=args.learner, objective=args.objective)


def _option(args, parameter: str) -> str:
    """The option that sets a library parameter."""
    if parameter == "weights0":
        return "--alpha0" if args.alpha0 is not None else "--weights0"
    return OPTIONS.get(parameter, parameter)


def _out_dirs(args) -> list[str]:
    """One folder per K of --iterations: --out with {K} replaced (a single K needs no {K})."""
    ks = sorted(set(args.iterations)) if args.command == "render" else [0]
    if len(ks) > 1 and "{K}" not in args.out:
        raise UsageError(f"--out: with several --iterations ({','.join(map(str, ks))}) it must contain {{K}}, "
                         f"got {args.out!r}")
    dirs = [args.out.replace("{K}", str(k)) for k in ks]
    from .files.outputs import check_targets

    try:
        check_targets(dirs)
    except ValueError as e:
        raise UsageError(f"--out: {e}") from None
    return dirs


def _main(argv) -> None:
    args = build_parser().parse_args(argv)
    out_dirs = _out_dirs(args)
    try:
        variant = backend.set_variant(args.variant)
    except backend.BackendError as e:
        raise UsageError(str(e)) from None
    from .files import outputs
    from .method.run import ConfigError, groundtruth, run_series, versions

    try:
        config = _configuration(args) if args.command == "render" else None
        if config is not None:
            config.validate()
        scene = load_scene(args.scene, args.resolution)
        if args.threads is not None:   # after loading: see backend.set_threads
            backend.set_threads(args.threads)
        if config is not None:
            results = run_series(scene, config, args.iterations)
        else:
            results = [groundtruth(scene, args.spp, args.max_depth, args.seed)]
    except ConfigError as e:
        raise UsageError(f"{_option(args, e.parameter)}: {e.message}") from None
    except SceneLoadError as e:
        raise UsageError(str(e)) from None
    outputs.write(results, out_dirs, {**versions(), "variant": variant, "scene": os.path.abspath(args.scene)})


def main(argv=None) -> int:
    try:
        _main(sys.argv[1:] if argv is None else argv)
    except UsageError as e:
        print(f"localbalance: {e}" if not str(e).startswith("localbalance") else str(e), file=sys.stderr)
        return EXIT_USAGE
    return 0


if __name__ == "__main__":
    sys.exit(main())
