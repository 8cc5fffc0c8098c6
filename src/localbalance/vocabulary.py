"""The names the whole project shares: learning modes, strategies, objectives, the
paper's choices, the keys of ``stats.json``, the kinds of figure and the keys of the
tables' rows (the Mitsuba variants are backend.VARIANTS). Every other list of them (the
CLI's choices, the schema's enums, the catalogue's grammar, the plots, the report's
captions, the tables' columns) comes from here or is tested against it
(tests/test_vocabulary.py). Pure Python: importing it loads neither Mitsuba nor Dr.Jit.
"""

from __future__ import annotations

# How the weights at the primary hit are learned: not at all (fixed weights), on the
# direct-lighting integrand (Lu et al. 2013, Sbert et al. 2019) or on the full one (the paper's).
MODES = ("none", "direct", "global")
LEARNED_MODES = MODES[1:]
# a ground truth's illumination: direct lighting (max_depth 2), or every bounce; the
# learning modes' words for the same two integrands
ILLUMINATIONS = LEARNED_MODES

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


# The rays a sample traces, by type, in the order of stats.json's rays_per_sample_by_type:
# the camera ray (one per pair of samples), the ray into the scene of the emitters alone
# that gives p_L for every direction, the shadow rays of next-event estimation, and the
# closest-hit rays (x → z, then the path's BSDF samples).
RAY_TYPES = ("camera", "emitter_scene", "shadow", "closest_hit")


class Stat:
    """The keys of stats.json (method.run writes them, the CLI adds the versions and the
    scene; STAT_KEYS is their set): every key a render folder holds is one of these."""

    V = "variance"                      # eq. 2's V: per-sample, at a fixed primary hit, mean over pixels
    V_IMAGE = "variance_image"          # the jittered image's per-sample V
    V_RENDER = "variance_render"        # eq. 2's V of the final render alone: the learned weights'
    JOB_CLOCK = "job_wall_clock_s"      # the job's own clock: learning + rendering, s (compilation apart)
    T_LEARN = "time_learn_s"            # of which learning
    T_LEARN_ITERATIONS = "time_learn_iterations_s"   # [s] of each learning iteration, pass and step
    T_RENDER = "time_render_s"          # of which the final render
    T_COMPILE = "time_compile_s"        # the warm-up that compiles every kernel, apart
    N = "spp"                           # total samples per pixel, learning included
    N_IMAGE = "spp_image"               # samples per pixel averaged into the image
    EFFICIENCY_JOB_CLOCK = "efficiency_job_clock"                # 1/(V·T), T the job's own clock
    EFFICIENCY_PER_SAMPLE = "efficiency_per_sample"              # 1/(V·N)
    EFFICIENCY_IMAGE_JOB_CLOCK = "efficiency_image_job_clock"    # 1/(V_image·T), T the job's own clock
    EFFICIENCY_IMAGE_PER_SAMPLE = "efficiency_image_per_sample"  # 1/(V_image·N)
    MEAN_LUMINANCE = "mean_luminance"   # the image's mean luminance
    STANDARD_ERROR = "standard_error"   # its standard error (the z test against a ground truth)
    INVALID = "invalid_samples"         # samples dropped for a NaN/Inf value
    SAMPLES_PER_SECOND = "samples_per_second"
    SAMPLES_PER_CAMERA_RAY = "samples_per_camera_ray"            # defaults.PAIR
    RAYS_PER_SAMPLE = "rays_per_sample"                  # all of the run's samples, learning included
    RAYS_PER_SAMPLE_BY_TYPE = "rays_per_sample_by_type"  # {RAY_TYPES[i]: rays per sample}
    RESOLUTION = "resolution"           # [W, H] of the outputs: the lattice
    FILM_RESOLUTION = "film_resolution" # [W, H] of the film the lattice is taken from
    STRIDE = "stride"                   # the lattice's stride S: outputs are (W/S)×(H/S)
    RECONSTRUCTION_FILTER = "reconstruction_filter"   # the film's; the estimates are box-filter means
    STRATEGIES = "strategies"           # their names, in the order of the weights
    LEARNING = "learning"               # one of MODES
    M = "learn_spp"
    K = "iterations"
    ALPHA0 = "alpha0"
    SEED = "seed"
    LEARNER = "learner"                 # a name of learning.learners.LEARNERS
    OBJECTIVE = "objective"             # one of OBJECTIVES
    CONTROL_VARIATE_FALLBACK = "control_variate_fallback_pixels"   # pixels whose a stayed 0 (learning.control); None: no control variate
    # the rest of a render's configuration, as `localbalance time` re-runs it
    SCENE = "scene"                     # the scene file, absolute path
    MAX_DEPTH = "max_depth"
    WEIGHTS0 = "weights0"               # starting weights, in the order of STRATEGIES
    LEARNING_IN_IMAGE = "learning_in_image"
    PIXEL_JITTER = "pixel_jitter"
    INTEGRATOR = "integrator"           # "path" in a ground truth's folder, absent in a render's
    MITSUBA = "mitsuba"                 # the versions and the variant that rendered it
    DRJIT = "drjit"
    VARIANT = "variant"


STAT_KEYS = frozenset(value for name, value in vars(Stat).items() if name.isupper())


class Row:
    """The keys of a row of the figures' tables and of the validation table
    (measure.analysis computes them, measure.columns formats them, the plots and the
    claims read them); a summarised value ``k`` has its standard error in ``k + SE``, the
    error's degrees of freedom in ``k + DF``, and, where a best is read from it, those of
    its mean over the seeds after the first in ``k + HELD_OUT + SE`` and ``+ DF``."""

    SE = "_se"                                  # suffix: standard error over the seeds
    DF = "_df"                                  # suffix: its degrees of freedom
    HELD_OUT = "_held_out"                      # infix: over the seeds after the first
    SCENE = "scene"
    NAME = "name"                               # the render's name (pipeline.names)
    STRATEGIES = "strategies"                   # their count
    LEARNING = "learning"
    M = "learn_spp"
    K = "iterations"
    ALPHA0 = "alpha0"
    LEARNER = "learner"
    OBJECTIVE = "objective"
    N = "spp"
    FILM = "film_resolution"                    # the film's width; the lattice's is FILM / STRIDE
    STRIDE = "stride"
    SEED = "seed"
    SEEDS = "seeds"                             # how many seeds a summarised row has
    REFERENCE = "reference"                     # whether the row is its figure's reference
    V = "V"                                     # eq. 2's V
    V_IMAGE = "V_image"
    EPSILON_REL = "epsilon_rel"                 # timed: per sample over the time ratio
    EPSILON_REL_IMAGE = "epsilon_rel_image"
    EPSILON_REL_PER_SAMPLE = "epsilon_rel_per_sample"
    EPSILON_REL_IMAGE_PER_SAMPLE = "epsilon_rel_image_per_sample"
    EPSILON_REL_WEIGHTS = "epsilon_rel_weights"  # per sample, the final render's V alone
    EPSILON_REL_PER_SAMPLE_AT_STATED_N = "epsilon_rel_per_sample_at_stated_N"   # at the supplemental's N, from the phases
    EPSILON_REL_JOB_CLOCK = "epsilon_rel_job_clock"  # timed by each job's own clock, for comparison
    EPSILON_REL_RAYS = "epsilon_rel_rays"       # per sample times rays_ref / rays: rays as the cost
    RAYS = "rays_per_sample"
    T_JOB_CLOCK = "T_job_clock"                 # the job's own wall clock, s
    TIMED = "timed"                             # whether the timing stage timed the row's render
    TIME_RATIO = "time_ratio"                   # T / T_reference, measured side by side
    Z = "z"
    Z_MAX = "z_max"
    VALID = "valid"


class Timed:
    """The keys of `localbalance time`'s JSON (method.timing writes them)."""

    FOLDERS = "folders"                 # folder -> its measurements, below
    RATIO = "time_ratio"                # median over the rounds of T / T_ref, same round
    RATIO_SE = "time_ratio_se"          # its standard error (STANDARD_ERROR says how: method.timing.SE_DEFINITION)
    SECONDS = "seconds"                 # the folder's whole-run T, median over the rounds
    ROUND_RATIOS = "round_ratios"       # T / T_ref of every round
    ROUND_SECONDS = "round_seconds"     # T of every round
    RENDER_SPP_TIMED = "render_spp_timed"   # render samples per pixel timed (scaled to N − K·M)
    WALL = "wall_seconds"               # what a round spent on the run that timed it (median; shared by its K's)
    PER_PASS = "fixed_cost_per_pass_s"  # a render pass's fixed cost, from the reduced renders (timing.Clocked)
    REFERENCE = "reference"             # the folder every ratio is relative to
    ROUNDS = "rounds"                   # the rounds run
    MIN_ROUNDS = "min_rounds"           # the rounds asked for (--rounds)
    MAX_ROUNDS = "max_rounds"           # the most rounds, going on to the target
    TARGET_SE = "target_se"             # the relative SE every ratio is taken to (null: R rounds)
    RENDER_SPP = "render_spp"           # the most render samples per pixel timed
    STANDARD_ERROR = "standard_error"   # how time_ratio_se is computed
    ORDER = "order"                     # the order of the configurations in the rounds
