"""A claim's value written in its unit (localbalance.claims.units): the digits of each
unit, the sign of a difference, the standard error after the value, and a dash for a
value that is missing."""

import math

import pytest

from localbalance.claims.units import format_value, measured


def test_each_unit_writes_its_digits():
    """% and pp are of a fraction, written in percent with 1 decimal and the unit after a
    space; g and × with 3 significant digits; α (and any other unit) with 3 decimals; a
    sign only where asked, and a minus always.
    Caught: the % branch without its factor 100 (0.1234 written "0.1 %")."""
    assert format_value(0.1234, "%") == "12.3 %"
    assert format_value(1.5, "%") == "150.0 %"
    assert format_value(0.05, "pp", sign=True) == "+5.0 pp"
    assert format_value(-0.025, "pp", sign=True) == "-2.5 pp"
    assert format_value(0.05, "pp") == "5.0 pp"
    assert format_value(1234.5, "g") == "1.23e+03"
    assert format_value(0.012345, "g") == "0.0123"
    assert format_value(1.5, "×") == "1.5"
    assert format_value(2.0, "×", sign=True) == "+2"
    assert format_value(0.3, "α") == "0.300"


@pytest.mark.parametrize("unit", ["%", "pp", "g", "×", "α"])
def test_a_missing_value_is_a_dash(unit):
    """None and NaN are written "–" in every unit, with or without a standard error; a
    missing error leaves the value alone.
    Caught: `missing` replaced by `value is None` in format_value (NaN written "nan %")."""
    for value in (None, math.nan, float("nan")):
        assert format_value(value, unit) == "–"
        assert format_value(value, unit, sign=True) == "–"
        assert measured(value, 0.01, unit) == "–"
    assert measured(0.5, None, unit) == measured(0.5, math.nan, unit) == format_value(0.5, unit, sign=unit == "pp")


def test_the_error_follows_the_value_in_its_unit():
    """measured: the value ± its standard error, the unit once at the end for % and pp (the
    error in percent too, with 1 decimal), the error with 2 significant digits for g and ×
    and 3 decimals for α; a pp difference carries its sign, a % value does not.
    Caught: measured without the removesuffix of the value's unit ("12.3 % ± 0.6 %")."""
    assert measured(0.1234, 0.0056, "%") == "12.3 ± 0.6 %"
    assert measured(0.05, 0.01, "pp") == "+5.0 ± 1.0 pp"
    assert measured(-0.05, 0.01, "pp") == "-5.0 ± 1.0 pp"
    assert measured(1234.0, 56.0, "g") == "1.23e+03 ± 56"
    assert measured(1.5, 0.0123, "×") == "1.5 ± 0.012"
    assert measured(0.3, 0.0123, "α") == "0.300 ± 0.012"
