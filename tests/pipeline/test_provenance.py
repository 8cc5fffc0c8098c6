"""The content stamps (localbalance.pipeline.provenance): a job's code is the closure of
its imports, and a stamp changes only with its module's content."""

import os
from pathlib import Path

from localbalance.pipeline import provenance

ROOT = Path(__file__).resolve().parents[2]


def test_closure_follows_relative_absolute_and_function_level_imports():
    """Caught: relative imports resolved from the package's top instead of the importing
    module's subpackage (method.run's ``from .passes`` then names no module)."""
    cli = set(provenance.closure("cli"))
    assert cli >= {"cli", "method.run", "method.integrator", "method.passes", "learning.sums", "files.scenes"}
    assert "method.integrator" not in provenance.closure(ROOT / "workflow/scripts/material_ids.py")
    plot = set(provenance.closure(ROOT / "workflow/scripts/plot.py", "figures.kinds.maps"))   # a plot job's
    assert {"figures.kinds", "figures.kinds.maps", "figures.common", "measure.analysis"} <= plot
    assert "method.run" not in plot


def test_closure_has_every_package_init_on_the_way():
    """Python runs a package's ``__init__`` before its modules: editing one must rerun the jobs
    of every module below it. Caught: the closure without the ``__init__`` entries."""
    closure = set(provenance.closure("measure.metrics"))
    assert closure == {"__init__", "backend", "measure", "measure.metrics"}, closure


def test_stamps_change_only_with_content(tmp_path):
    first = provenance.stamps(tmp_path, "vocabulary")
    assert [Path(p).name for p in first] == ["__init__.sha256", "backend.sha256", "vocabulary.sha256"]
    first = first[-1:]
    os.utime(first[0], (1, 1))
    provenance.stamps(tmp_path, "vocabulary")
    assert os.stat(first[0]).st_mtime == 1      # unchanged content: untouched
    Path(first[0]).write_text("stale")
    provenance.stamps(tmp_path, "vocabulary")
    assert os.stat(first[0]).st_mtime > 1 and Path(first[0]).read_text() != "stale"
