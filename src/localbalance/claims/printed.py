"""The supplemental's value of a claim's row: from the numbers it prints (its ε_rel, or its
V and T where the two disagree) or the claims file's own, and the notes that say which."""

from __future__ import annotations

from collections.abc import Mapping

from .spec import AT_STATED_N, BEST, FIGURE_TABLES, PER_SAMPLE_KEY, RAYS_KEY, TIMED_KEY, Claim, ClaimError, Quantity, printed_block


def _printed_value(key: str, entry: dict, printed_ref: dict, from_VT: bool = False) -> float | None:
    """A printed column's value of a key: ε_rel as printed (timed, and by rays: the
    supplemental's cost is its clock); per sample ε_rel·T/T_ref (its 3–4 printed digits,
    where V_ref/V has 2); V as printed. ``from_VT``: ε_rel read from the printed V and T
    instead, V_ref·T_ref/(V·T), and per sample V_ref/V."""
    if entry is printed_ref and key in (TIMED_KEY, RAYS_KEY, PER_SAMPLE_KEY, AT_STATED_N):
        return 1.0
    if key in (TIMED_KEY, RAYS_KEY):
        if from_VT:
            return printed_ref["V"] * printed_ref["T"] / (entry["V"] * entry["T"])
        return entry["epsilon_rel"] / 100.0
    if key in (PER_SAMPLE_KEY, AT_STATED_N):
        if from_VT:
            return printed_ref["V"] / entry["V"]
        return entry["epsilon_rel"] / 100.0 * entry["T"] / printed_ref["T"]
    if key == "V":
        return entry["V"]
    return None


def printed_disagreement(entry: dict, printed_ref: dict) -> float | None:
    """ε_rel = V_ref·T_ref / (V·T) of a printed column's V and T where it disagrees with
    the printed ε_rel beyond the rounding of the printed digits (V to 0.01, T to 1 s),
    else None."""
    from_VT = printed_ref["V"] * printed_ref["T"] / (entry["V"] * entry["T"])
    rounding = 0.005 / entry["V"] + 0.005 / printed_ref["V"] + 0.5 / entry["T"] + 0.5 / printed_ref["T"]
    return from_VT if abs(from_VT / (entry["epsilon_rel"] / 100.0) - 1.0) > rounding else None


def _printed_entries(q: Quantity, printed: Mapping) -> list[tuple[dict, dict]] | None:
    """(column, reference) of every printed column a quantity reads; None where none is printed."""
    if q.table not in FIGURE_TABLES:
        return None
    block = printed_block(q.table, printed)
    out = []
    for scene in q.scenes:
        if scene not in block:
            return None
        figure = block[scene]
        if q.learning == "none":
            out.append((figure["reference"], figure["reference"]))
        elif q.learning in figure:
            columns = figure[q.learning]
            out += [(columns[q.K], figure["reference"])] if q.K is not None else [
                (c, figure["reference"]) for c in columns.values()]
        else:
            return None
    return out


def paper_value(q: Quantity, printed: Mapping, from_VT: bool = False) -> float | None:
    """The supplemental's value of a quantity from the numbers Figs. 6–10 print (a curves
    table reads those of the scene's renders figure; ``from_VT``: ε_rel from the printed
    V and T); None where it prints none."""
    entries = _printed_entries(q, printed)
    if not entries:
        return None
    values = [_printed_value(q.key, e, ref, from_VT) for e, ref in entries]
    if None in values:
        return None
    if q.best is None and len(values) != 1:
        raise ClaimError(f"{q}: the supplemental prints {len(values)} values; take the best")
    return BEST[q.best](values) if q.best else values[0]


def supplemental_value(claim: Claim, printed: Mapping, from_VT: bool = False) -> float | None:
    """The supplemental's value of the row: of its quantity, or of the difference (the
    ratio, for ``reaches``) of its two (``from_VT``: read from the printed V and T)."""
    left = claim.supplemental if claim.supplemental is not None else paper_value(claim.quantity, printed, from_VT)
    if isinstance(claim.than, Quantity):
        right = paper_value(claim.than, printed, from_VT)
        return None if left is None or right is None else left - right
    return left


def printed_disagrees(claim: Claim, printed: Mapping) -> bool:
    """Whether a printed column the row reads has a V and T that disagree with its
    printed ε_rel beyond rounding (then the row is decided against both readings)."""
    return claim.supplemental is None and any(
        entry is not reference and printed_disagreement(entry, reference) is not None
        for q in (claim.quantity, claim.than) if isinstance(q, Quantity) and not q.best
        and q.key in (TIMED_KEY, PER_SAMPLE_KEY, RAYS_KEY, AT_STATED_N)
        for entry, reference in _printed_entries(q, printed) or ())


def printed_note(claim: Claim, printed: Mapping) -> list[str]:
    """Where the printed V and T of a column the row reads disagree with its printed ε_rel."""
    notes = []
    for q in (claim.quantity, claim.than):
        if not isinstance(q, Quantity) or q.best or q.key not in (TIMED_KEY, PER_SAMPLE_KEY, RAYS_KEY):
            continue
        for entry, reference in _printed_entries(q, printed) or ():
            if entry is not reference and (from_VT := printed_disagreement(entry, reference)) is not None:
                notes.append(f"the supplemental's V and T give ε_rel {100 * from_VT:.1f} %, its printed "
                             f"ε_rel {entry['epsilon_rel']:g} % (beyond rounding; the per-sample value "
                             f"follows ε_rel·T/T_ref)")
    return notes
