"""Per-pixel learned MIS balance (Murray et al., EG 2020), as a Mitsuba 3 integrator.

Importing the package loads neither Mitsuba nor Dr.Jit. It points Dr.Jit's CPU backend
at a usable libLLVM (:mod:`localbalance.backend`; this must happen before drjit loads),
and arranges that once Mitsuba is imported, by anyone, the ``localbalance`` integrator is
registered whenever a JIT variant is set, so that ``import localbalance; import mitsuba
as mi; mi.set_variant("llvm_ad_rgb"); mi.load_dict({"type": "localbalance"})`` works.

The layout: ``method`` (the integrator, passes, runs and the timing stage; Mitsuba),
``learning`` (sums, Newton steps, learners, pooling; numpy), ``measure`` (variances,
efficiencies, table rows and their standard errors over seeds), ``files`` (render
folders, EXR, scenes, tables, atomic writes), ``pipeline`` (what the workflow renders,
times and draws; names, provenance, the cluster's profile), ``claims`` (the
supplemental's claims decided against the tables, the claims page and the results doc)
and ``figures``; ``supplemental`` holds what the supplemental states, ``vocabulary`` and
``defaults`` the names and values the rest share, ``host`` the machine a record names,
``cli`` the command line.
"""

import importlib
import importlib.abc
import importlib.util
import sys

from . import backend

__version__ = "0.1.0"

# The package's modules that define classes deriving from Mitsuba types: a variant switch
# reloads them all, so that each class derives from the new variant's types.
MITSUBA_MODULES = ("method.integrator",)

_registered_variant = None   # the variant MITSUBA_MODULES were last (re)loaded under


def _register(old: str | None, new: str) -> None:
    """Mitsuba variant callback: (re)load MITSUBA_MODULES (which register the integrator)
    under ``new``, a variant the integrator runs on."""
    global _registered_variant
    if new not in backend.JIT_VARIANTS or new == _registered_variant:
        return
    for name in MITSUBA_MODULES:
        module = sys.modules.get(f"{__name__}.{name}")
        if module is None:
            importlib.import_module(f".{name}", __name__)
        else:
            importlib.reload(module)
    _registered_variant = new


def _hook_mitsuba(mi) -> None:
    """Have Mitsuba call _register on every variant change (and now, if a variant is set)."""
    mi.detail.add_variant_callback(_register)
    if mi.variant() is not None:
        _register(None, mi.variant())


class _AfterMitsubaImport(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds ``mitsuba`` with the other finders, and hooks it once it has loaded."""

    def find_spec(self, name, path, target=None):
        if name != "mitsuba":
            return None
        sys.meta_path.remove(self)          # once: let the other finders answer
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.loader is not None:
            self._loader, spec.loader = spec.loader, self
        return spec

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module):
        self._loader.exec_module(module)
        _hook_mitsuba(sys.modules["mitsuba"])   # mitsuba replaces its module by an alias


backend.configure_llvm()   # raises BackendError, naming the fix, if drjit loaded first
if "mitsuba" in sys.modules:
    _hook_mitsuba(sys.modules["mitsuba"])
else:
    sys.meta_path.insert(0, _AfterMitsubaImport())
