"""localbalance.measure.metrics' scalar rules."""

import math

import pytest

from localbalance.measure import metrics


def test_efficiency_is_one_over_V_T_and_refuses_no_time():
    """ε = 1/(V·T); inf where V = 0; a ValueError naming T where T ≤ 0.
    Caught: efficiency returning inf at T = 0 (the old fallback), which a stats.json then
    published as an infinitely efficient render."""
    assert metrics.efficiency(0.5, 4.0) == pytest.approx(0.5)
    assert math.isinf(metrics.efficiency(0.0, 4.0))
    for T in (0.0, -1.0):
        with pytest.raises(ValueError, match="T > 0"):
            metrics.efficiency(0.5, T)
