"""The names the whole project shares: learning modes, strategies, objectives, the paper's
choices, and the keys of ``stats.json`` (the Mitsuba variants are backend.VARIANTS). Every
other list of them (the CLI's choices, the schema's enums, the catalogue's grammar, the
tables' columns) comes from here or is tested against it (tests/test_vocabulary.py). Pure
Python: importing it loads neither Mitsuba nor Dr.Jit.
"""

from __future__ import annotations

# How the weights at the primary hit are learned: not at all (fixed weights), on the
# direct-lighting integrand (Lu et al. 2013, Sbert et al. 2019) or on the full one (the paper's).
MODES = ("none", "direct", "global")
LEARNED_MODES = MODES[1:]

# The strategies at the primary hit, by count, in the order of every weight array.
STRATEGIES = {2: ("light", "brdf"), 3: ("light", "brdf", "uniform")}

# What a learner minimises per pixel: V (the paper's), or its share of the image's V̄·c̄.
OBJECTIVES = ("variance", "efficiency")
PAPER_OBJECTIVE = "variance"
PAPER_LEARNER = "newton"


def reference_weights(strategies: int) -> tuple[float, ...]:
    """The reference every efficiency is relative to: α = 0.5 (two), 1/3 each (three)."""
    if strategies not in STRATEGIES:
        raise ValueError(f"strategies: must be one of {', '.join(map(str, STRATEGIES))}, got {strategies}")
    return (0.5, 0.5) if strategies == 2 else (1 / 3,) * 3


class Stat:
    """The keys of stats.json (method.run writes them, the CLI adds the versions and the
    scene; STAT_KEYS is their set): every key a render folder holds is one of these."""

    V = "variance"                      # eq. 2's V: per-sample, at a fixed primary hit, mean over pixels
    V_IMAGE = "variance_image"          # the jittered image's per-sample V
    V_RENDER = "variance_render"        # eq. 2's V of the final render alone: the learned weights'
    T = "time_s"                        # learning + rendering, s (compilation apart)
    T_LEARN = "time_learn_s"            # the learning iterations' share of T
    T_RENDER = "time_render_s"          # the final render's share of T
    T_COMPILE = "time_compile_s"        # the kernels' compilation, not in T
    N = "spp"                           # total samples per pixel, learning included
    N_IMAGE = "spp_image"               # samples per pixel averaged into the image
    EFFICIENCY = "efficiency"           # 1/(V·T)
    EFFICIENCY_PER_SAMPLE = "efficiency_per_sample"              # 1/(V·N)
    EFFICIENCY_IMAGE = "efficiency_image"                        # 1/(V_image·T)
    EFFICIENCY_IMAGE_PER_SAMPLE = "efficiency_image_per_sample"  # 1/(V_image·N)
    MEAN_LUMINANCE = "mean_luminance"   # the image's mean luminance
    STANDARD_ERROR = "standard_error"   # its standard error (the z test against a ground truth)
    INVALID = "invalid_samples"         # samples dropped for a NaN/Inf value
    SAMPLES_PER_SECOND = "samples_per_second"
    SAMPLES_PER_CAMERA_RAY = "samples_per_camera_ray"            # defaults.PAIR
    RESOLUTION = "resolution"           # [width, height]
    STRATEGIES = "strategies"           # their names, in the order of the weights
    LEARNING = "learning"               # one of MODES
    M = "learn_spp"
    K = "iterations"
    ALPHA0 = "alpha0"
    WEIGHTS0 = "weights0"
    LEARNING_IN_IMAGE = "learning_in_image"
    PIXEL_JITTER = "pixel_jitter"
    MAX_DEPTH = "max_depth"
    SEED = "seed"
    LEARNER = "learner"                 # a name of learning.learners.LEARNERS
    OBJECTIVE = "objective"             # one of OBJECTIVES
    INTEGRATOR = "integrator"           # a ground truth's: Mitsuba's "path"
    MITSUBA = "mitsuba"                 # the versions and the variant that rendered it
    DRJIT = "drjit"
    VARIANT = "variant"
    SCENE = "scene"                     # the scene file, an absolute path


STAT_KEYS = frozenset(value for name, value in vars(Stat).items() if name.isupper())
