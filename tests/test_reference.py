"""tests/reference.py's statistics against table values."""

import pytest

from reference import FALSE_ALARM, Z, t_bound


def test_student_t_helpers():
    """Table values: t_{10, 0.975} = 2.228, t_{30, 0.9995} = 3.646; the normal limit."""
    assert t_bound(0.05, 10) == pytest.approx(2.2281, abs=1e-4)
    assert t_bound(0.001, 30) == pytest.approx(3.6460, abs=1e-4)
    assert t_bound(FALSE_ALARM, 1e9) == pytest.approx(Z, abs=2e-3)
