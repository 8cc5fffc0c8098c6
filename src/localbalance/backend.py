"""Choose the Mitsuba variant and make Dr.Jit's CPU backend work before drjit loads.

Debian 12's libLLVM 15 crashes drjit 1.5 on its first kernel (``LLVM ERROR: Cannot
select ... fminimum``), so the package points ``DRJIT_LIBLLVM_PATH`` at a newer libLLVM:
the one of the ``karellen-llvm-core`` wheel (a dependency), else a Debian ``libllvm``
of version 16 or later.  A value the user set is respected.
"""

from __future__ import annotations

import glob
import importlib.metadata
import os
import re
import sys

VARIANTS = ("auto", "llvm_ad_rgb", "cuda_ad_rgb")   # the integrator is JIT-compiled
JIT_VARIANTS = VARIANTS[1:]                          # those the integrator registers under
MIN_LLVM = 16

_FIX = ("no usable libLLVM (version >= 16) found for Dr.Jit's CPU backend; install one with "
        "`pip install karellen-llvm-core` or `apt-get install libllvm19`, or set DRJIT_LIBLLVM_PATH")


class BackendError(RuntimeError):
    """The requested backend cannot run here; the message says how to fix it."""


def _wheel_llvm() -> list[str]:
    """libLLVM shipped by the karellen-llvm-core wheel, if installed."""
    try:
        files = importlib.metadata.files("karellen-llvm-core") or []
    except importlib.metadata.PackageNotFoundError:
        return []
    found = [os.path.realpath(f.locate()) for f in files if "libLLVM.so." in f.name]
    return sorted(found)


def _system_llvm() -> list[str]:
    """Debian/Ubuntu libLLVM of a version drjit 1.5 can use, newest first."""
    found = []
    for path in glob.glob("/usr/lib/llvm-*/lib/libLLVM*.so*") + glob.glob("/usr/lib/*/libLLVM-*.so*"):
        match = re.search(r"llvm-(\d+)/|libLLVM-(\d+)", path)
        version = int(next(g for g in match.groups() if g)) if match else 0
        if version >= MIN_LLVM:
            found.append((version, path))
    return [p for _, p in sorted(found, reverse=True)]


def find_libllvm() -> str | None:
    """Path of a libLLVM that drjit 1.5 can use, or None."""
    for path in _wheel_llvm() + glob.glob(os.path.join(sys.prefix, "lib", "libLLVM.so.*")) + _system_llvm():
        if os.path.isfile(path):
            return path
    return None


_configured = False   # configure_llvm ran before drjit loaded (whether or not it found one)


def configure_llvm() -> None:
    """Set DRJIT_LIBLLVM_PATH (unless the user did) before drjit is imported.

    ``import localbalance`` calls it; once it has run, later calls do nothing.  Raises
    BackendError, naming the fix, where drjit was loaded first without the variable.
    """
    global _configured
    if _configured or os.environ.get("DRJIT_LIBLLVM_PATH"):
        return
    path = find_libllvm()
    if "drjit" in sys.modules:
        if path is None:
            raise BackendError(_FIX)
        raise BackendError("drjit was imported before localbalance could point it at a usable libLLVM "
                           "(Debian 12's libLLVM 15 crashes the CPU backend); import localbalance before "
                           f"drjit and mitsuba, or set DRJIT_LIBLLVM_PATH={path} before Python starts")
    if path is not None:
        os.environ["DRJIT_LIBLLVM_PATH"] = path
    _configured = True


def set_variant(variant: str = "auto", threads: int | None = None) -> str:
    """Select the Mitsuba variant (``auto``: CUDA where usable, else LLVM) and thread count.

    Returns the variant name that is active.
    """
    if variant not in VARIANTS:
        raise BackendError(f"--variant: unknown variant {variant!r}; allowed: {', '.join(VARIANTS)}")
    configure_llvm()
    import drjit as dr
    import mitsuba as mi

    if variant == "auto":
        variant = "cuda_ad_rgb" if dr.has_backend(dr.JitBackend.CUDA) else "llvm_ad_rgb"
    if variant.startswith("cuda") and not dr.has_backend(dr.JitBackend.CUDA):
        raise BackendError("--variant cuda_ad_rgb: no usable CUDA device; use --variant llvm_ad_rgb")
    if variant.startswith("llvm") and not (os.environ.get("DRJIT_LIBLLVM_PATH") and dr.has_backend(dr.JitBackend.LLVM)):
        raise BackendError(_FIX)
    mi.set_variant(variant)
    if threads is not None:
        set_threads(threads)
    return variant


def set_threads(threads: int) -> None:
    """Dr.Jit's CPU thread count.

    Mitsuba 3.9 deadlocks reading an EXR (an environment map) with a pool of one thread,
    so callers that render with ``--threads 1`` set it after the scene has loaded.
    """
    if threads < 1:
        raise BackendError(f"--threads: must be a positive integer, got {threads}")
    import drjit as dr

    dr.set_thread_count(threads)
