"""The package as a library: what ``import localbalance`` sets up."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

SRC = Path(__file__).parents[1] / "src"


def python(code_or_args, env_drop=("DRJIT_LIBLLVM_PATH",)):
    """Run this interpreter on the source tree, without the variables in ``env_drop``."""
    env = {k: v for k, v in os.environ.items() if k not in env_drop}
    env["PYTHONPATH"] = str(SRC)
    args = ["-c", code_or_args] if isinstance(code_or_args, str) else code_or_args
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, timeout=300)


# --- import localbalance --------------------------------------------------------------------------

NOTEBOOK = """
import json, os
import localbalance
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
scene = mi.cornell_box()
scene["sensor"]["film"].update(width=8, height=6)
integrator = mi.load_dict({"type": "localbalance"})
image = mi.render(mi.load_dict(scene), integrator=integrator, spp=4)
print(json.dumps({"llvm": os.environ.get("DRJIT_LIBLLVM_PATH"), "integrator": type(integrator).__name__,
                  "shape": list(image.shape), "mean": float(mi.Float(image.array).numpy().mean())}))
"""


def test_import_sets_up_the_cpu_backend_and_registers_the_integrator():
    # Without DRJIT_LIBLLVM_PATH, Debian 12's libLLVM 15 aborts drjit on the first kernel.
    proc = python(NOTEBOOK)
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["llvm"] and os.path.isfile(out["llvm"])
    assert out["integrator"] == "LocalBalanceIntegrator" and out["shape"] == [6, 8, 3]
    assert np.isfinite(out["mean"]) and out["mean"] > 0.01


def test_import_after_drjit_warns_with_the_fix():
    proc = python("import drjit\nimport localbalance\nimport mitsuba as mi\nmi.set_variant('llvm_ad_rgb')\n"
                  "print(mi.load_dict({'type': 'localbalance'}))")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "RuntimeWarning" in proc.stderr and "Traceback" not in proc.stderr
    assert "import localbalance before drjit" in proc.stderr and "DRJIT_LIBLLVM_PATH=/" in proc.stderr
    assert proc.stdout.startswith("LocalBalanceIntegrator")
