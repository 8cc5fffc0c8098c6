"""Tables written three ways, CSV (exact values, for programs), Markdown and LaTeX
(formatted, for people), from rows (dicts) and columns: a missing value is an error, and
a column's ``absent`` text is what a None value reads as."""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from ..vocabulary import Row
from .atomic import write_text


@dataclass(frozen=True)
class Column:
    """A table column: row key, header, and how its values read in Markdown and LaTeX.

    With ``se`` the row also holds ``<key>_se``, its standard error: a CSV column of its
    own, and "value ± se" in Markdown and LaTeX (the value alone when NaN, one seed);
    with ``df`` also ``<key>_df``, that error's degrees of freedom (a CSV column alone).
    ``absent`` is what a None value reads as (a timed quantity of an untimed render);
    without it a None value, like a missing key, is an error.
    """

    key: str
    title: str
    fmt: Callable[[object], str] = str
    se: bool = False
    absent: str | None = None
    df: bool = False

    def keys(self) -> list[str]:
        return [self.key] + [self.key + Row.SE] * self.se + [self.key + Row.DF] * self.df

    def value(self, row: dict) -> object:
        """The row's value; ValueError naming the column and the row when it has none."""
        if self.key not in row or (row[self.key] is None and self.absent is None):
            raise ValueError(f"table column {self.key!r}: no value in the row of "
                             f"{row.get(Row.SCENE, '?')}/{row.get(Row.NAME, row.get('id', '?'))}")
        return row[self.key]

    def values(self, row: dict) -> list[object]:
        """The row's value and, with ``se``, its standard error (the CSV's cells)."""
        return [self.value(row), *(row[k] for k in self.keys()[1:])]

    def cell(self, row: dict) -> str:
        value = self.value(row)
        if value is None:
            return self.absent
        text = self.fmt(value)
        se = row[self.key + Row.SE] if self.se else None
        return text if missing(se) else f"{text} ± {self.fmt(se)}"

    def without_se(self) -> Column:
        return replace(self, se=False, df=False)


def missing(value: object) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def formatter(spec: str) -> Callable[[object], str]:
    def fmt(value: object) -> str:
        return "n/a" if missing(value) else format(value, spec)

    return fmt


def markdown_table(rows: Sequence[dict], columns: Sequence) -> list[str]:
    """The lines of a Markdown table of ``rows``: a header of the columns' titles, then a
    line a row of their cells (``column.cell(row)``), a cell's "|" escaped."""
    lines = ["| " + " | ".join(c.title for c in columns) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    return lines + ["| " + " | ".join(c.cell(r).replace("|", "\\|") for c in columns) + " |" for r in rows]


def write_table(rows: Sequence[dict], columns: Sequence[Column], stem: str | os.PathLike,
                caption: str = "") -> None:
    """Write ``stem``.csv, .md and .tex, each atomically, once all three are made."""
    stem = os.fspath(stem)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([k for c in columns for k in c.keys()])
    writer.writerows([[_csv_value(v) for c in columns for v in c.values(row)] for row in rows])

    cells = [[c.cell(row) for c in columns] for row in rows]
    md = markdown_table(rows, columns)

    tex = [r"\begin{tabular}{" + "l" * len(columns) + "}", r"\hline",
           " & ".join(_latex(c.title) for c in columns) + r" \\", r"\hline"]
    tex += [" & ".join(_latex(v) for v in r) + r" \\" for r in cells]
    tex += [r"\hline", r"\end{tabular}"]
    if caption:
        tex = [r"\begin{table}", r"\centering", *tex, r"\caption{" + _latex(caption) + "}",
               r"\end{table}"]
    write_text(stem + ".csv", buf.getvalue())
    write_text(stem + ".md", (f"{caption}\n\n" if caption else "") + "\n".join(md) + "\n")
    write_text(stem + ".tex", "\n".join(tex) + "\n")


def read_table(path: str | os.PathLike) -> list[dict]:
    """Read a CSV written by write_table back into rows of numbers, booleans and strings."""
    with open(path, newline="", encoding="utf-8") as f:
        return [{k: _parse(v) for k, v in row.items()} for row in csv.DictReader(f)]


def _csv_value(value: object) -> object:
    if isinstance(value, (list, tuple)):
        return " ".join(str(v) for v in value)
    return "" if value is None else value


def _parse(text: str) -> object:
    if text in ("True", "False"):
        return text == "True"
    if text == "":
        return None
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


_LATEX = {"&": r"\&", "%": r"\%", "_": r"\_", "#": r"\#", "ε": r"$\varepsilon$",
          "α": r"$\alpha$", "₀": r"$_0$", "κ": r"$\kappa$", "η": r"$\eta$", "ρ": r"$\rho$",
          "–": "--", "*": ""}


def _latex(text: str) -> str:
    return "".join(_LATEX.get(ch, ch) for ch in str(text))
