"""The comparison's own rules (localbalance.figures.kinds.comparison): what a caption says
of a row's standard error."""

import math

import pytest

from localbalance.figures import common
from localbalance.figures.kinds import comparison
from localbalance.vocabulary import Row


def _row(se):
    return {Row.EPSILON_REL: 1.25, Row.EPSILON_REL + Row.SE: se,
            Row.EPSILON_REL_PER_SAMPLE: 1.5, Row.EPSILON_REL_PER_SAMPLE + Row.SE: se,
            Row.V: 0.5, Row.TIME_RATIO: 1.2}


@pytest.mark.parametrize("se, shown", [(None, None), (0.0, "0.0"), (0.021, "2.1")])
def test_a_caption_gives_the_standard_error_a_row_has_and_no_other(se, shown):
    """A row of one seed (no standard error) has no ± in its caption; a row whose standard
    error is 0 shows ± 0.0, as it shows any other.
    Caught: a missing standard error drawn as 0 (the old _percent), so that an SE of 0 and
    none looked the same."""
    caption = comparison.caption(_row(se), reference=False)
    assert caption.startswith("ε_rel = 125.0"), caption
    if shown is None:
        assert "±" not in caption and math.isnan(common.percent(_row(se), Row.EPSILON_REL)[1])
    else:
        assert caption.count(f"± {shown} %") == 2, caption
