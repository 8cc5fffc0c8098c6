"""The names the whole project shares: learning modes, strategies, objectives, the
paper's choices, and the keys of ``stats.json``. Every other list of them (the CLI's
choices, the schema's enums, the catalogue's grammar, the tables' columns) comes from
here or is tested against it. Pure Python: importing it loads neither Mitsuba nor Dr.Jit.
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
    """The keys of stats.json that the measurements read (method.run writes them)."""

    V = "variance"                      # eq. 2's V: per-sample, at a fixed primary hit, mean over pixels
    V_IMAGE = "variance_image"          # the jittered image's per-sample V
    V_RENDER = "variance_render"        # eq. 2's V of the final render alone: the learned weights'
    T = "time_s"                        # learning + rendering, s (compilation apart)
    N = "spp"                           # total samples per pixel, learning included
    N_IMAGE = "spp_image"               # samples per pixel averaged into the image
    EFFICIENCY = "efficiency"           # 1/(V·T)
    EFFICIENCY_PER_SAMPLE = "efficiency_per_sample"              # 1/(V·N)
    EFFICIENCY_IMAGE = "efficiency_image"                        # 1/(V_image·T)
    EFFICIENCY_IMAGE_PER_SAMPLE = "efficiency_image_per_sample"  # 1/(V_image·N)
    STRATEGIES = "strategies"           # their names, in the order of the weights
    LEARNING = "learning"               # one of MODES
    M = "learn_spp"
    K = "iterations"
    ALPHA0 = "alpha0"
    SEED = "seed"
    LEARNER = "learner"                 # a name of learning.learners.LEARNERS
    OBJECTIVE = "objective"             # one of OBJECTIVES
    # the rest of a render's configuration, as `localbalance time` re-runs it
    SCENE = "scene"                     # the scene file, absolute path
    RESOLUTION = "resolution"           # [W, H] of the outputs
    MAX_DEPTH = "max_depth"
    WEIGHTS0 = "weights0"               # starting weights, in the order of STRATEGIES
    LEARNING_IN_IMAGE = "learning_in_image"
    PIXEL_JITTER = "pixel_jitter"
    VARIANT = "variant"
    INTEGRATOR = "integrator"           # "path" in a ground truth's folder, absent in a render's
    T_LEARN = "time_learn_s"            # the learning iterations' share of T
    T_RENDER = "time_render_s"          # the final render's share of T


class Timed:
    """The keys of `localbalance time`'s JSON (method.timing writes them)."""

    FOLDERS = "folders"                 # folder -> its measurements, below
    RATIO = "time_ratio"                # median over the rounds of T / T_ref, same round
    RATIO_SE = "time_ratio_se"          # its standard error (STANDARD_ERROR says how)
    SECONDS = "seconds"                 # the folder's whole-run T, median over the rounds
    ROUND_RATIOS = "round_ratios"       # T / T_ref of every round
    ROUND_SECONDS = "round_seconds"     # T of every round
    RENDER_SPP_TIMED = "render_spp_timed"   # render samples per pixel timed (scaled to N − K·M)
    WALL = "wall_seconds"               # what a round spent on the run that timed it (median; shared by its K's)
    PER_PASS = "fixed_cost_per_pass_s"  # a render pass's fixed cost, from the reduced renders (timing.Clocked)
    REFERENCE = "reference"             # the folder every ratio is relative to
    ROUNDS = "rounds"
    RENDER_SPP = "render_spp"           # the most render samples per pixel timed
    STANDARD_ERROR = "standard_error"   # how time_ratio_se is computed
    ORDER = "order"                     # the order of the configurations in the rounds
