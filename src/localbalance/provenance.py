"""Content stamps of the package's modules, so that editing one reruns exactly the jobs
whose code imports it (Snakemake compares modification times, not contents).

A job's code is the import closure, within the package, of its script or entry module;
each module has a stamp file holding its content hash, rewritten only when it changes.
"""

from __future__ import annotations

import ast
import hashlib
import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).parent
PACKAGE = PACKAGE_DIR.name


def _imports(path: Path) -> set[str]:
    """The package modules ``path`` imports, anywhere in it (function-level imports too)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    inside = path.parent == PACKAGE_DIR
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1 and inside:
                base = node.module
            elif node.level == 0 and node.module and node.module.split(".")[0] == PACKAGE:
                base = ".".join(node.module.split(".")[1:]) or None
            else:
                continue
            names = [base] if base else [alias.name for alias in node.names]
            found.update(n.split(".")[0] for n in names)
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[1] for a in node.names
                         if a.name.startswith(PACKAGE + ".") and a.name.count(".") >= 1)
    return {m for m in found if (PACKAGE_DIR / f"{m}.py").exists()}


def closure(*entries: str | os.PathLike) -> list[str]:
    """Package modules that the given files or module names import, directly or not."""
    todo = [Path(e) if str(e).endswith(".py") else PACKAGE_DIR / f"{e}.py" for e in entries]
    seen: set[str] = set()
    while todo:
        path = todo.pop()
        if path.parent == PACKAGE_DIR:
            if path.stem in seen:
                continue
            seen.add(path.stem)
        todo += [PACKAGE_DIR / f"{m}.py" for m in _imports(path) - seen]
    return sorted(seen)


def stamps(stamp_dir: str | os.PathLike, *entries: str | os.PathLike) -> list[str]:
    """Stamp files of the import closure of ``entries``, each rewritten only when its
    module's content hash changed (so its modification time is that of the change)."""
    out = []
    for module in closure(*entries):
        digest = hashlib.sha256((PACKAGE_DIR / f"{module}.py").read_bytes()).hexdigest()
        path = Path(stamp_dir) / f"{module}.sha256"
        if not path.exists() or path.read_text() != digest:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".partial")
            tmp.write_text(digest)
            os.replace(tmp, path)
        out.append(str(path))
    return out
