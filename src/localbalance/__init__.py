"""Per-pixel learned MIS balance (Murray et al., EG 2020), as a Mitsuba 3 integrator.

Importing the package points Dr.Jit's CPU backend at a usable libLLVM (see
:mod:`localbalance.backend`; it must happen before drjit loads) and has Mitsuba register
the ``localbalance`` integrator whenever a variant it runs on is set, so that
``import localbalance; mi.set_variant("llvm_ad_rgb"); mi.load_dict({"type": "localbalance"})``
works, in a notebook too.
"""

import importlib
import sys
import warnings

from . import backend

__version__ = "0.1.0"

_integrator_variant = None   # the variant localbalance.integrator was (re)loaded under


def _register(old: str | None, new: str) -> None:
    """Mitsuba variant callback: (re)load the integrator module, which registers it, under ``new``."""
    global _integrator_variant
    if new not in backend.VARIANTS or new == _integrator_variant:
        return
    module = sys.modules.get(f"{__name__}.integrator")
    if module is None:
        importlib.import_module(".integrator", __name__)
    else:   # its classes derive from the previous variant's types
        importlib.reload(module)
    _integrator_variant = new


try:
    backend.configure_llvm()
except backend.BackendError as e:
    warnings.warn(str(e), RuntimeWarning, stacklevel=2)

import mitsuba as _mi  # noqa: E402  (after configure_llvm: drjit reads DRJIT_LIBLLVM_PATH as it loads)

_mi.detail.add_variant_callback(_register)
if _mi.variant() is not None:
    _register(None, _mi.variant())
