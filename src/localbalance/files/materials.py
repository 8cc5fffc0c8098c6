"""The materials of the supplemental's Table 1 and their Mitsuba BSDFs.

The package's ``data/materials.yaml`` is the single source of the numbers (package data,
so an installed wheel has it too); the scene generator (``scenes/generate.py``) turns each
entry into a Mitsuba BSDF with :func:`bsdf_dict`, so no value is typed twice.  Shapes
carry the BSDF id ``mat-<table id>``.
"""

from __future__ import annotations

import os
from importlib.resources import files
from pathlib import Path

import yaml

from .tables import Column

#: Table 1 as shipped in the package (a Traversable: a plain path unless installed zipped).
DEFAULT_PATH = files(__package__.rpartition(".")[0]) / "data" / "materials.yaml"   # localbalance/data

#: Table 1's ids in the table's order; a material-id image stores indices into this.
MATERIAL_IDS = ("1", "2", "3", "4.a", "4.b", "4.c", "5", "6", "7", "8", "9", "10", "11")

#: BSDF id prefix of every shape's material, and the id allowed for emitters' shapes.
PREFIX = "mat-"
EMITTER_ID = "mat-emitter"

_FIELDS = {"lambert": ("albedo",), "ggx": ("roughness", "eta", "k")}


def load_materials(path: str | os.PathLike | None = None) -> dict[str, dict]:
    """Table 1 as ``{id: entry}`` in table order; raises ValueError on a malformed file."""
    path = Path(path) if path is not None else DEFAULT_PATH
    entries = yaml.safe_load(path.read_text(encoding="utf-8"))["materials"]
    table = {}
    for entry in entries:
        mid, kind = str(entry["id"]), entry.get("type")
        missing = [k for k in _FIELDS.get(kind, ()) if k not in entry]
        if kind not in _FIELDS or missing:
            raise ValueError(f"{path}: material {mid!r}: type {kind!r}, missing {missing}")
        table[mid] = {**entry, "id": mid}
    if tuple(table) != MATERIAL_IDS:
        raise ValueError(f"{path}: ids {tuple(table)} differ from Table 1's {MATERIAL_IDS}")
    return table


def _rgb(values) -> dict:
    return {"type": "rgb", "value": [float(v) for v in values]}


def bsdf_dict(entry: dict) -> dict:
    """Mitsuba dict of a Table 1 entry: Lambert -> ``diffuse``, GGX -> ``roughconductor``."""
    if entry["type"] == "lambert":
        return {"type": "diffuse", "reflectance": _rgb(entry["albedo"])}
    if entry["type"] == "ggx":
        return {"type": "roughconductor", "distribution": "ggx", "alpha": float(entry["roughness"]),
                "eta": _rgb(entry["eta"]), "k": _rgb(entry["k"])}
    raise ValueError(f"material {entry.get('id')!r}: unknown type {entry['type']!r}")


def bsdf_id(material_id: str) -> str:
    """Mitsuba BSDF id of a Table 1 id, e.g. ``"4.a"`` -> ``"mat-4.a"``."""
    return PREFIX + material_id


def _vector(value: object) -> str:
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in value) + ")"
    return str(value)



def material_rows(materials: dict) -> tuple[list[dict], list[Column]]:
    """Rows and columns of Table 1 from ``load_materials()``.

    Each entry's own keys become columns (in first-seen order), vectors as (r, g, b); a
    cell of a key that a material does not have (a lambert's roughness) is empty.
    """
    keys = {}
    for entry in materials.values():
        keys.update(dict.fromkeys(k for k in entry if k != "id"))
    rows = [{**dict.fromkeys(keys), **entry, "id": mid} for mid, entry in materials.items()]
    return rows, [Column("id", "#")] + [Column(k, k, _vector, absent="") for k in keys]
