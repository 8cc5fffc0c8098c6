"""The kinds of figure that the catalogue's figures name (pipeline.catalogue), one module each,
``figures/kinds/<kind>.py``, holding:

- ``DRAWS``: what its figures draw (the plotting rule's message);
- ``FILES``: the extensions of the files it writes (pdf, png, and e.g. gif);
- ``plot(inputs, outputs, <parameters>)``: from a figure's table and render folders to its
  files; the parameters, by name, are those of figures.smk's PLOT_PARAMETERS it needs,
  and its plotting rule passes exactly those (``parameters``);
- its drawing, which imports matplotlib (figures.common) where it draws.

FIGURE_KINDS is the modules of this folder: a new kind is a new module. A kind's module
is imported by name (``kind``), so that a plot job imports only its own kind, whose module
figures.smk adds to that job's code stamps. The DAG build imports every kind and no
matplotlib.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from types import ModuleType

FIGURE_KINDS = tuple(sorted(m.name for m in pkgutil.iter_modules(__path__)))


def kind(name: str) -> ModuleType:
    """The module of the kind ``name``."""
    if name not in FIGURE_KINDS:
        raise ValueError(f"figure kind {name!r}: no such kind; allowed: {', '.join(FIGURE_KINDS)}")
    return importlib.import_module(f"{__name__}.{name}")


def parameters(name: str) -> tuple[str, ...]:
    """The parameters that the plot of ``name`` takes besides its inputs and outputs: those
    its plotting rule passes (workflow/rules/figures.smk), so that a parameter the plot does
    not name, or one misspelt, fails the DAG build."""
    return tuple(inspect.signature(kind(name).plot).parameters)[2:]
