"""The plots' parameters: each plot names what it takes, and its plotting rule passes
exactly that (localbalance.figures.plots.parameters, workflow/rules/figures.smk)."""

import ast
import inspect
from pathlib import Path

from localbalance.figures import plots
from localbalance.vocabulary import FIGURE_KINDS

SRC = Path(__file__).resolve().parents[2] / "src"


def test_every_kind_has_a_plot_that_names_its_parameters():
    """Every figure kind has a plot; each takes (inputs, outputs, named parameters) and no
    catch-all, so that a parameter its rule misspells is an error, never dropped.
    Caught: `**_` put back on plots.colormap."""
    assert set(plots.PLOTS) == set(FIGURE_KINDS)
    for kind, plot in plots.PLOTS.items():
        params = list(inspect.signature(plot).parameters.values())
        assert [p.name for p in params[:2]] == ["inputs", "outputs"], kind
        assert all(p.kind is p.POSITIONAL_OR_KEYWORD for p in params), f"{kind}: {params}"
        assert plots.parameters(kind) == tuple(p.name for p in params[2:])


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
