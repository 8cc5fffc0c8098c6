"""``localbalance``: render one configuration, or a ground truth with Mitsuba's ``path``.

Bad input ends with one line on stderr naming the option and what it allows, exit
status 2, and nothing written.
"""

from __future__ import annotations

import argparse
import os
import sys

from . import backend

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
    parts = text.lower().split("x")
    try:
        values = [int(p) for p in parts]
    except ValueError:
        values = []
    if len(values) not in (1, 2) or min(values, default=0) <= 0:
        raise argparse.ArgumentTypeError(f"must be R or WxH with positive integers, got {text!r}")
    return (values[0], values[-1])


def weight_list(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be comma-separated numbers like 0.4,0.4,0.2, got {text!r}") from None


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="Mitsuba scene file (XML)")
    p.add_argument("--out", required=True, help="output folder (created; files appear whole or not at all)")
    p.add_argument("--resolution", type=resolution, help="R or WxH: overrides the film size ($resx, $resy)")
    p.add_argument("--max-depth", type=int, default=6,
                   help="longest path, Mitsuba's meaning: 1 emitters only, 2 direct lighting, -1 infinite (default 6)")
    p.add_argument("--seed", type=non_negative_int, default=0, help="random seed (default 0)")
    p.add_argument("--variant", default="auto", choices=backend.VARIANTS,
                   help="Mitsuba variant; auto: cuda_ad_rgb where a CUDA device is usable, else llvm_ad_rgb")
    p.add_argument("--threads", type=positive_int, help="CPU threads for Dr.Jit (default: all cores)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="localbalance", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    r = sub.add_parser("render", help="learn per-pixel balance weights and render (method.md §1-3)",
                       description="Learn the per-pixel MIS balance weights by Newton steps, render, "
                                   "and write image.exr, variance.exr, weights.exr, weights_history.npz, stats.json.")
    _common(r)
    r.add_argument("--strategies", type=int, choices=(2, 3), default=2,
                   help="2: light + BRDF; 3: light + BRDF + uniform hemisphere (default 2)")
    r.add_argument("--learning", choices=("none", "direct", "global"), default="none",
                   help="none: fixed weights; direct: learn on direct lighting (Lu et al., Sbert et al.); "
                        "global: learn on the full integrand (the paper's method)")
    r.add_argument("--iterations", type=non_negative_int, default=0, help="K, Newton iterations")
    r.add_argument("--learn-spp", type=non_negative_int, default=0, help="M, learning samples per pixel per iteration")
    start = r.add_mutually_exclusive_group()
    start.add_argument("--alpha0", type=float, help="starting BRDF weight, two strategies, in [0.1, 0.9] (default 0.5)")
    start.add_argument("--weights0", type=weight_list,
                       help="starting weights light,brdf[,uniform], each >= 0.1, summing to 1 (default: equal)")
    r.add_argument("--spp", type=positive_int, default=64, help="N, total samples per pixel, learning included")
    r.add_argument("--exclude-learning-samples", action="store_true",
                   help="leave the learning samples out of the image (they still count in N and T)")

    g = sub.add_parser("groundtruth", help="Mitsuba's path integrator, with per-pixel variance",
                       description="Render with Mitsuba's own path integrator; write image.exr, variance.exr, stats.json.")
    _common(g)
    g.add_argument("--spp", type=positive_int, default=1024, help="samples per pixel (default 1024)")
    return parser


def load_scene(path: str, size: tuple[int, int] | None):
    """Load a scene file, overriding the film size through $resx/$resy."""
    import mitsuba as mi

    if not os.path.isfile(path):
        raise UsageError(f"scene: no such file {path!r}")
    params = {"resx": size[0], "resy": size[1]} if size else {}
    try:
        scene = mi.load_file(path, **params)
    except Exception as e:  # Mitsuba raises RuntimeError with a multi-line message
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise UsageError(f"scene: cannot load {path!r}: {first}") from None
    if size and tuple(int(v) for v in scene.sensors()[0].film().crop_size()) != size:
        raise UsageError(f"--resolution: the scene {path!r} does not take $resx/$resy for its film size")
    return scene


def _configuration(args):
    from .render import Configuration

    weights0 = args.weights0
    if args.alpha0 is not None:
        if args.strategies != 2:
            raise UsageError("--alpha0: only with --strategies 2; use --weights0 light,brdf,uniform")
        weights0 = (1 - args.alpha0, args.alpha0)
        if not 0.1 <= args.alpha0 <= 0.9:
            raise UsageError(f"--alpha0: must be in [0.1, 0.9], got {args.alpha0:g}")
    return Configuration(strategies=args.strategies, learning=args.learning, iterations=args.iterations,
                         learn_spp=args.learn_spp, weights0=weights0, spp=args.spp, max_depth=args.max_depth,
                         seed=args.seed, learning_in_image=not args.exclude_learning_samples)


def _main(argv) -> None:
    args = build_parser().parse_args(argv)
    try:
        variant = backend.set_variant(args.variant)
    except backend.BackendError as e:
        raise UsageError(str(e)) from None
    from . import integrator  # noqa: F401  (registers the integrator with Mitsuba)
    from .render import ConfigError, groundtruth, run, versions, write_result

    try:
        config = _configuration(args) if args.command == "render" else None
        if config is not None:
            config.validate()
        scene = load_scene(args.scene, args.resolution)
        if args.threads is not None:   # after loading: see backend.set_threads
            backend.set_threads(args.threads)
        if config is not None:
            result = run(scene, config)
        else:
            result = groundtruth(scene, args.spp, args.max_depth, args.seed)
    except ConfigError as e:
        raise UsageError(str(e)) from None
    write_result(result, args.out, {**versions(), "variant": variant, "scene": os.path.abspath(args.scene)})


def main(argv=None) -> int:
    try:
        _main(sys.argv[1:] if argv is None else argv)
    except UsageError as e:
        print(f"localbalance: {e}" if not str(e).startswith("localbalance") else str(e), file=sys.stderr)
        return EXIT_USAGE
    return 0


if __name__ == "__main__":
    sys.exit(main())
