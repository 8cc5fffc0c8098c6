"""A claim's value written in its unit: % and pp (of a fraction), g and × (3 digits), α
(3 decimals); with its standard error for the tables and notes."""

from __future__ import annotations

from ..files.tables import missing


def format_value(value, unit: str, sign: bool = False) -> str:
    """A value in its unit: % and pp (of a fraction), g (3 digits), α (3 decimals)."""
    if missing(value):
        return "–"
    plus = "+" if sign else ""
    if unit in ("%", "pp"):
        return f"{100 * value:{plus}.1f} {unit}"
    return f"{value:{plus}.3g}" if unit in ("g", "×") else f"{value:{plus}.3f}"


def _format_se(se, unit: str) -> str:
    return f"{100 * se:.1f}" if unit in ("%", "pp") else f"{se:.2g}" if unit in ("g", "×") else f"{se:.3f}"


def measured(x, se, unit: str) -> str:
    """A value ± its standard error in its unit (the value alone without an error)."""
    text = format_value(x, unit, sign=unit == "pp")
    if missing(se) or text == "–":
        return text
    if unit in ("%", "pp"):
        return f"{text.removesuffix(' ' + unit)} ± {_format_se(se, unit)} {unit}"
    return f"{text} ± {_format_se(se, unit)}"
