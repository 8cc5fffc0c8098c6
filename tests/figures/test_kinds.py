"""The registry of the kinds of figure (localbalance.figures.kinds): every kind a module
with what it shows, its files and a plot that names its parameters, which its plotting
rule passes exactly (workflow/rules/figures.smk); and a DAG build that reads them all
without matplotlib."""

import ast
import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest

from localbalance.figures import kinds

SRC = Path(__file__).resolve().parents[2] / "src"


def test_every_kind_has_a_plot_that_names_its_parameters():
    """Every figure kind has a plot; each takes (inputs, outputs, named parameters) and no
    catch-all, so that a parameter its rule misspells is an error, never dropped.
    Caught: `**_` put back on plots.colormap."""
    for kind in kinds.FIGURE_KINDS:
        params = list(inspect.signature(kinds.kind(kind).plot).parameters.values())
        assert [p.name for p in params[:2]] == ["inputs", "outputs"], kind
        assert all(p.kind is p.POSITIONAL_OR_KEYWORD for p in params), f"{kind}: {params}"
        assert kinds.parameters(kind) == tuple(p.name for p in params[2:])


def test_every_kind_says_what_it_draws_and_writes_a_pdf_and_a_png():
    """Each module of figures/kinds/ is a kind, and each kind says what it draws and writes
    at least the PDF and the PNG (the report's); an unknown kind is an error naming the
    kinds. Caught, when the registry listed the modules by hand: a kind's module left out
    of FIGURE_KINDS (a module that no rule draws); since, the registry is the folder's modules."""
    modules = {p.stem for p in (SRC / "localbalance/figures/kinds").glob("*.py")} - {"__init__"}
    assert modules == set(kinds.FIGURE_KINDS)
    for kind in kinds.FIGURE_KINDS:
        module = kinds.kind(kind)
        assert isinstance(module.DRAWS, str) and module.DRAWS, kind
        assert module.FILES[:2] == ("pdf", "png"), kind
    assert kinds.kind("convergence").FILES == ("pdf", "png", "gif")
    with pytest.raises(ValueError, match="figure kind 'pie': no such kind; allowed: colormap, comparison"):
        kinds.kind("pie")


def test_the_dag_builds_reading_of_the_kinds_loads_no_matplotlib():
    """What the DAG build reads of every kind (the registry, each module's DRAWS, FILES and
    plot parameters), in a fresh interpreter, leaves matplotlib unloaded (about 0.5 s of
    every DAG build); drawing one loads it. Caught: `import matplotlib` at the top of
    figures/kinds/__init__.py."""
    code = ("import sys\n"
            "from localbalance.figures import kinds\n"
            "for k in kinds.FIGURE_KINDS: kinds.kind(k).DRAWS, kinds.kind(k).FILES, kinds.parameters(k)\n"
            "loaded = sorted(m for m in sys.modules if m.split('.')[0] == 'matplotlib')\n"
            "assert not loaded, loaded\n"
            "kinds.kind('colormap').figure(11)\n"
            "assert 'matplotlib.pyplot' in sys.modules\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_no_function_of_the_package_swallows_keywords():
    """No function in src/ takes `**_`, a catch-all that drops whatever it is given.
    Caught: `**_` put back on plots.colormap."""
    found = []
    for path in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)) and node.args.kwarg \
                    and node.args.kwarg.arg == "_":
                found.append(f"{path.relative_to(SRC)}:{node.lineno}")
    assert not found, found
