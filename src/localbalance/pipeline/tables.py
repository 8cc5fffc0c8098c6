"""Tables written three ways, CSV (exact values, for programs), Markdown and LaTeX
(formatted, for people): the measurements of the figures, the validation against
the ground truth and Table 1 (the materials)."""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ..files.atomic import write_text


@dataclass(frozen=True)
class Column:
    """A table column: row key, header, and how its values read in Markdown and LaTeX.

    With ``se`` the row also holds ``<key>_se``, its standard error over seeds: a CSV
    column of its own, and "value ± se" in Markdown and LaTeX (the value alone when NaN).
    """

    key: str
    title: str
    fmt: Callable[[object], str] = str
    se: bool = False

    def keys(self) -> list[str]:
        return [self.key, f"{self.key}_se"] if self.se else [self.key]

    def cell(self, row: dict) -> str:
        text = self.fmt(row.get(self.key))
        se = row.get(f"{self.key}_se")
        if self.se and not _missing(se):
            return f"{text} ± {self.fmt(se)}"
        return text


def _missing(value: object) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def _number(spec: str) -> Callable[[object], str]:
    def fmt(value: object) -> str:
        return "–" if _missing(value) else format(value, spec)

    return fmt


def _percent(value: object) -> str:
    return "–" if _missing(value) else f"{100.0 * float(value):.1f} %"


def _yes(value: object) -> str:
    return "yes" if value else "**NO**"


def _vector(value: object) -> str:
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in value) + ")"
    return "–" if value is None else str(value)


_CONFIGURATION = (
    Column("scene", "scene"),
    Column("name", "configuration"),
    Column("strategies", "strategies"),
    Column("learning", "learning"),
    Column("learn_spp", "M"),
    Column("iterations", "K"),
    Column("alpha0", "α₀", _number("g")),
    Column("learner", "learner"),
    Column("objective", "objective"),
    Column("spp", "N"),
)

# One render and seed (the validation table)
MEASURE_COLUMNS = (
    *_CONFIGURATION,
    Column("seed", "seed"),
    Column("epsilon", "ε", _number(".3g")),
    Column("epsilon_rel", "ε_rel", _percent),
    Column("epsilon_rel_per_sample", "ε_rel (per sample)", _percent),
    Column("epsilon_rel_image", "ε_rel, image V", _percent),
    Column("epsilon_rel_image_per_sample", "ε_rel, image V (per sample)", _percent),
    Column("epsilon_rel_weights", "ε_rel, weights alone (per sample)", _percent),
    Column("V", "V (eq. 2)", _number(".3g")),
    Column("V_image", "V (image)", _number(".3g")),
    Column("T", "T (s)", _number(".2f")),
    Column("z", "z vs ground truth", _number("+.2f")),
    Column("valid", "agrees", _yes),
)

# One render over its seeds (the figures' tables): mean ± standard error
SUMMARY_COLUMNS = (
    *_CONFIGURATION,
    Column("reference", "reference", lambda v: "yes" if v else ""),
    Column("seeds", "seeds"),
    Column("epsilon", "ε", _number(".3g"), se=True),
    Column("epsilon_rel", "ε_rel", _percent, se=True),
    Column("epsilon_rel_per_sample", "ε_rel (per sample)", _percent, se=True),
    Column("epsilon_rel_image", "ε_rel, image V", _percent, se=True),
    Column("epsilon_rel_image_per_sample", "ε_rel, image V (per sample)", _percent, se=True),
    Column("epsilon_rel_weights", "ε_rel, weights alone (per sample)", _percent, se=True),
    Column("V", "V (eq. 2)", _number(".3g"), se=True),
    Column("V_image", "V (image)", _number(".3g"), se=True),
    Column("T", "T (s)", _number(".2f"), se=True),
    Column("z_max", "largest |z|", _number("+.2f")),
    Column("valid", "agrees", _yes),
)


def write_table(rows: Sequence[dict], columns: Sequence[Column], stem: str | os.PathLike,
                caption: str = "") -> None:
    """Write ``stem``.csv, .md and .tex, each atomically."""
    stem = os.fspath(stem)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    keys = [k for c in columns for k in c.keys()]
    writer.writerow(keys)
    writer.writerows([[_csv_value(row.get(k)) for k in keys] for row in rows])
    write_text(stem + ".csv", buf.getvalue())

    cells = [[c.cell(row) for c in columns] for row in rows]
    md = ["| " + " | ".join(c.title for c in columns) + " |",
          "|" + "|".join("---" for _ in columns) + "|"]
    md += ["| " + " | ".join(r) + " |" for r in cells]
    write_text(stem + ".md", (f"{caption}\n\n" if caption else "") + "\n".join(md) + "\n")

    tex = [r"\begin{tabular}{" + "l" * len(columns) + "}", r"\hline",
           " & ".join(_latex(c.title) for c in columns) + r" \\", r"\hline"]
    tex += [" & ".join(_latex(v) for v in r) + r" \\" for r in cells]
    tex += [r"\hline", r"\end{tabular}"]
    if caption:
        tex = [r"\begin{table}", r"\centering", *tex, r"\caption{" + _latex(caption) + "}",
               r"\end{table}"]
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


def material_rows(materials: dict) -> tuple[list[dict], list[Column]]:
    """Rows and columns of Table 1 from ``localbalance.materials.load_materials()``.

    Each entry's own keys become columns (in first-seen order), vectors as (r, g, b).
    """
    rows, keys = [], {}
    for mid, entry in materials.items():
        rows.append({**entry, "id": mid})
        keys.update(dict.fromkeys(k for k in entry if k != "id"))
    return rows, [Column("id", "#")] + [Column(k, k, _vector) for k in keys]
