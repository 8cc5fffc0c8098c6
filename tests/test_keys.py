"""The keys of stats.json and of the tables' rows are named once, as vocabulary.Stat and
vocabulary.Row members: no module of the package types one as a string where it reads or
writes a stats or row dict."""

import ast
from pathlib import Path

from localbalance.vocabulary import Row, Stat

SRC = Path(__file__).resolve().parents[1] / "src" / "localbalance"
VOCABULARIES = {"Row": Row, "Stat": Stat}
KEYS = {v: kind for kind, names in VOCABULARIES.items() for k, v in vars(names).items()
        if k.isupper() and isinstance(v, str)}
# the names the package gives a stats dict (a render folder's `.stats` too) or a table row
HOLDERS = {"stats", "row", "r", "ref", "reference", "x", "summary", "s_row"}


def _holder(node: ast.AST) -> str | None:
    """The name a subscript or get is made on: `row` of row["x"], `stats` of folder.stats["x"]."""
    if isinstance(node, ast.Attribute):
        return node.attr
    return node.id if isinstance(node, ast.Name) else None


def _is_member(node: ast.AST) -> bool:
    return (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
            and node.value.id in VOCABULARIES)


def literal_keys(path: Path) -> list[str]:
    """`file:line: 'key'` for each stats or row key typed as a string: a key of a dict
    display that has Stat or Row members among its keys, a subscript of a stats dict or row
    (HOLDERS), or the first argument of their get/pop/setdefault."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        keys = []
        if isinstance(node, ast.Dict) and any(_is_member(k) for k in node.keys if k is not None):
            keys = [k for k in node.keys if k is not None]
        elif isinstance(node, ast.Subscript) and _holder(node.value) in HOLDERS:
            keys = [node.slice]
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr in ("get", "pop", "setdefault") and node.args
              and _holder(node.func.value) in HOLDERS):
            keys = [node.args[0]]
        found += [f"{path.relative_to(SRC)}:{k.lineno}: {k.value!r} ({KEYS[k.value]})" for k in keys
                  if isinstance(k, ast.Constant) and isinstance(k.value, str) and k.value in KEYS]
    return found


def test_stats_and_row_keys_are_vocabulary_members():
    """Caught: `"mean_luminance"` typed in method/run.py's stats beside Stat members, and
    `r["scene"]` in pipeline/claims.py, where Stat.MEAN_LUMINANCE and Row.SCENE name them."""
    found = [hit for path in sorted(SRC.rglob("*.py")) if path.name != "vocabulary.py"
             for hit in literal_keys(path)]
    assert not found, "\n".join(found)
