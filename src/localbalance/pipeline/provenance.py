"""Content stamps of the package's modules, so that editing one reruns exactly the jobs
whose code imports it (Snakemake compares modification times, not contents).

A job's code is the import closure, within the package, of its script or entry module:
every module it imports, directly or not, and the ``__init__`` of every package on the
way (Python runs them too). Modules are named by their dotted path in the package
(``method.integrator``, ``__init__``); each has a stamp file holding its content hash,
rewritten only when the content changes.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parents[1]
PACKAGE = PACKAGE_DIR.name
INIT = "__init__"


def module_file(module: str) -> Path | None:
    """The file of a dotted module name of the package (``""`` or ``__init__``: the
    package's own ``__init__.py``), or None if there is no such module."""
    if module in ("", INIT):
        return PACKAGE_DIR / "__init__.py"
    base = PACKAGE_DIR.joinpath(*module.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def module_name(path: Path) -> str:
    """The dotted name in the package of one of its files (``__init__`` for the package's)."""
    parts = list(path.resolve().relative_to(PACKAGE_DIR).with_suffix("").parts)
    if parts[-1] == INIT:
        parts = parts[:-1]
    return ".".join(parts) or INIT


def _package_of(path: Path) -> list[str] | None:
    """The package (as parts below the top) that relative imports in ``path`` start from;
    None for a file outside the package (a workflow script)."""
    try:
        return list(path.resolve().parent.relative_to(PACKAGE_DIR).parts)
    except ValueError:
        return None


def _imports(path: Path) -> frozenset[str]:
    """The package modules ``path`` imports, anywhere in it (function-level imports too)."""
    stat = path.stat()
    return _imports_of(path.resolve(), stat.st_mtime_ns, stat.st_size)


@functools.cache
def _imports_of(path: Path, mtime_ns: int, size: int) -> frozenset[str]:
    """``_imports`` of one version of a file (its modification time and size): a DAG build
    asks for the closures of several entries, which share most of their modules."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = _package_of(path)
    found = set()
    for node in _statements(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level > 0:
                if package is None or node.level - 1 > len(package):
                    continue
                base = package[: len(package) - (node.level - 1)]
            elif node.module and node.module.split(".")[0] == PACKAGE:
                base = []
            else:
                continue
            module = [p for p in (node.module or "").split(".") if p]
            if node.level == 0:
                module = module[1:]
            base = base + module
            found.add(".".join(base))
            found.update(".".join(base + [alias.name]) for alias in node.names)  # submodules
        elif isinstance(node, ast.Import):
            found.update(".".join(a.name.split(".")[1:]) for a in node.names
                         if a.name.split(".")[0] == PACKAGE)
    out = set()
    for name in found:
        parts = name.split(".") if name else []
        for i in range(len(parts) + 1):   # the module and every package on its way
            prefix = ".".join(parts[:i]) or INIT
            if module_file(prefix) is not None:
                out.add(prefix)
    return frozenset(out)


def _statements(node: ast.AST):
    """Every statement in ``node``, nested ones too (an import is a statement; expressions,
    most of a module's nodes, hold none)."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.stmt | ast.excepthandler | ast.match_case):
            yield child
            yield from _statements(child)


def closure(*entries: str | os.PathLike) -> list[str]:
    """Package modules (dotted names) that the given files or module names import,
    directly or not, with the ``__init__`` of every package on the way."""
    todo = []
    for entry in entries:
        if str(entry).endswith(".py"):
            todo.append(Path(entry))
        elif (path := module_file(str(entry))) is not None:
            todo.append(path)
        else:
            raise ValueError(f"provenance: no module {entry!r} in {PACKAGE}")
    seen: set[str] = set()
    while todo:
        path = todo.pop()
        if _package_of(path) is not None:
            name = module_name(path)
            if name in seen:
                continue
            seen.add(name)
            parts = name.split(".") if name != INIT else []
            for i in range(len(parts)):   # the packages it lies in
                todo.append(module_file(".".join(parts[:i]) or INIT))
        todo += [module_file(m) for m in _imports(path) - seen]
    return sorted(seen)


def stamps(stamp_dir: str | os.PathLike, *entries: str | os.PathLike) -> list[str]:
    """Stamp files of the import closure of ``entries``, each rewritten only when its
    module's content hash changed (so its modification time is that of the change)."""
    out = []
    for module in closure(*entries):
        digest = hashlib.sha256(module_file(module).read_bytes()).hexdigest()
        path = Path(stamp_dir) / f"{module}.sha256"
        if not path.exists() or path.read_text() != digest:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".partial")
            tmp.write_text(digest)
            os.replace(tmp, path)
        out.append(str(path))
    return out
