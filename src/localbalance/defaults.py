"""Every default and bound of a render's parameters, once, with the checks that enforce
them (the CLI, the library, the catalogue and the schema read them from here).
Pure Python: importing it loads neither Mitsuba nor Dr.Jit.
"""

from __future__ import annotations

MAX_DEPTH = 6            # Mitsuba's meaning: 1 emitters seen directly, 2 direct lighting, -1 infinite
STRATEGY_COUNT = 2       # strategies at the primary hit: light and BRDF (vocabulary.STRATEGIES)
SPP = 64                 # a render's total samples per pixel N, learning included
GROUNDTRUTH_SPP = 1024   # a ground truth's samples per pixel
SEED = 0
MAX_WAVEFRONT = 1 << 24  # most samples in one pass (a kernel launch, between progress reports)
MAX_LANES = 1 << 18      # most lanes of one pass, each looping over its samples: its memory
STRIDE = 1               # the lattice of the film that is rendered: every S-th pixel each way
PAIR = 2                 # primary-hit samples per camera ray (eq. 2's V from their spread)
MIN_SPP = 2 * PAIR       # a phase of two pairs: the image's variance needs one
W_MIN = 0.1              # every weight stays in [0.1, 1 − 0.1·(S−1)]: the supplemental's clamp
TIMING_RENDER_SPP = 512  # `localbalance time`: most render samples per pixel timed (benchmarks/timing_subsample.py)


def check_spp(spp: int) -> None:
    """ValueError unless ``spp`` is even and at least MIN_SPP: pairs of samples share a
    camera ray, and the image's variance needs a phase of two pairs."""
    if spp < MIN_SPP or spp % PAIR:
        raise ValueError(f"must be an even number >= {MIN_SPP} (pairs of samples share a camera ray), got {spp}")


def check_learning_budget(spp: int, learn_spp: int, iterations: int) -> None:
    """ValueError unless the learning budget M·K fits in the total budget N."""
    if learn_spp * iterations > spp:
        raise ValueError(f"the total budget N = {spp} must be at least the learning budget "
                         f"M*K = {learn_spp}*{iterations} = {learn_spp * iterations}")


def check_max_rounds(max_rounds: int, rounds: int) -> None:
    """ValueError unless the timing stage's most rounds are at least its first R rounds
    (the CLI's --max-rounds and --rounds, a budget's timing.max_rounds and rounds)."""
    if max_rounds < rounds:
        raise ValueError(f"must be at least rounds ({rounds}), got {max_rounds}")


def check_weights(weights: tuple[float, ...]) -> None:
    """ValueError unless ``weights`` sum to 1 and each is ≥ W_MIN (the clamp region)."""
    if abs(sum(weights) - 1.0) > 1e-6:
        raise ValueError(f"weights must sum to 1, got {sum(weights):g}")
    if min(weights) < W_MIN - 1e-9:
        raise ValueError(f"each weight must be at least {W_MIN} (so at most {1 - W_MIN * (len(weights) - 1):g})")


def check_stride(stride: int, film_size: tuple[int, int] | None = None) -> None:
    """ValueError unless ``stride`` is a positive integer dividing the film's width and height."""
    if not isinstance(stride, int) or stride < 1:
        raise ValueError(f"must be a positive integer, got {stride!r}")
    if film_size is not None and (film_size[0] % stride or film_size[1] % stride):
        raise ValueError(f"must divide the film's width and height ({film_size[0]}x{film_size[1]}), got {stride}")
