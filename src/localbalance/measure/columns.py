"""The columns of the measurement tables, each listed once: the validation against the
ground truth (one render and seed) and the figures' tables (one render over its seeds).
A timed quantity of a render that the timing stage did not time reads "not timed"."""

from __future__ import annotations

from ..files.tables import Column, formatter, missing
from ..vocabulary import Row

NOT_TIMED = "not timed"   # the cell of a timed quantity in a row the timing stage does not time


def _percent(value: object) -> str:
    return "n/a" if missing(value) else f"{100.0 * float(value):.1f} %"


def _yes(value: object) -> str:
    return "yes" if value else "**NO**"



CONFIGURATION_COLUMNS = (
    Column(Row.SCENE, "scene"),
    Column(Row.NAME, "configuration"),
    Column(Row.STRATEGIES, "strategies"),
    Column(Row.LEARNING, "learning"),
    Column(Row.M, "M"),
    Column(Row.K, "K"),
    Column(Row.ALPHA0, "α₀", formatter("g")),
    Column(Row.LEARNER, "learner"),
    Column(Row.OBJECTIVE, "objective"),
    Column(Row.N, "N"),
    Column(Row.FILM, "film"),
    Column(Row.STRIDE, "stride"),
)

# The measured values, each once: with its standard error over the seeds and its degrees
# of freedom in the figures' tables; the timing stage's (``absent``) and the held-out
# means (over the seeds after the first, that a best is chosen on) only there
MEASURED = (
    Column(Row.EPSILON_REL, "ε_rel (timed)", _percent, se=True, df=True, absent=NOT_TIMED),
    Column(Row.EPSILON_REL_PER_SAMPLE, "ε_rel (per sample)", _percent, se=True, df=True),
    Column(Row.EPSILON_REL_IMAGE, "ε_rel, image V (timed)", _percent, se=True, df=True, absent=NOT_TIMED),
    Column(Row.EPSILON_REL_IMAGE_PER_SAMPLE, "ε_rel, image V (per sample)", _percent, se=True, df=True),
    Column(Row.EPSILON_REL_WEIGHTS, "ε_rel, weights alone (per sample)", _percent, se=True, df=True),
    Column(Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N, "ε_rel per sample at the supplemental's N, from the phases",
           _percent, se=True, df=True),
    Column(Row.EPSILON_REL_PER_SAMPLE + Row.HELD_OUT, "ε_rel (per sample), the seeds after the first",
           _percent, se=True, df=True),
    Column(Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N + Row.HELD_OUT,
           "ε_rel at the supplemental's N, the seeds after the first", _percent, se=True, df=True),
    Column(Row.EPSILON_REL_RAYS, "ε_rel, rays as the cost", _percent, se=True, df=True),
    Column(Row.EPSILON_REL_RAYS + Row.HELD_OUT, "ε_rel, rays as the cost, the seeds after the first", _percent,
           se=True, df=True),
    Column(Row.EPSILON_REL_JOB_CLOCK, "ε_rel (the job's own clock)", _percent, se=True, df=True),
    Column(Row.TIME_RATIO, "T/T_ref (timing stage)", formatter(".3f"), se=True, df=True, absent=NOT_TIMED),
    Column(Row.V, "V (eq. 2)", formatter(".3g"), se=True, df=True),
    Column(Row.V_IMAGE, "V (image)", formatter(".3g"), se=True, df=True),
    Column(Row.RAYS, "rays per sample", formatter(".3f"), se=True, df=True),
    Column(Row.T_JOB_CLOCK, "T, the job's own clock (s)", formatter(".2f"), se=True, df=True),
)

# One render and seed (the validation table): no timing stage, no standard errors
VALIDATION_COLUMNS = (
    *CONFIGURATION_COLUMNS,
    Column(Row.SEED, "seed"),
    *(c.without_se() for c in MEASURED if c.absent is None and not c.key.endswith(Row.HELD_OUT)),
    Column(Row.Z, "z vs ground truth", formatter("+.2f")),
    Column(Row.VALID, "agrees", _yes),
)

# One render over its seeds (the figures' tables): mean ± standard error
SUMMARY_COLUMNS = (
    *CONFIGURATION_COLUMNS,
    Column(Row.REFERENCE, "reference", lambda v: "yes" if v else ""),
    Column(Row.SEEDS, "seeds"),
    Column(Row.TIMED, "timed", lambda v: "yes" if v else NOT_TIMED),
    *MEASURED,
    Column(Row.Z_MAX, "largest |z|", formatter("+.2f")),
    Column(Row.VALID, "agrees", _yes),
)
