"""Snakemake as the tests run it: in a workdir (a copy of the workflow) with that copy's
package, one helper for every test module that runs the real workflow."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path


def snakemake(workdir: Path, *args: str, check: bool = True, timeout: int = 900) -> subprocess.CompletedProcess:
    """Run snakemake in ``workdir`` with the package of ``workdir/src``; as `.venv/bin/snakemake`
    does, without the environment's bin folder on PATH (the rules run the CLI through
    Snakemake's own interpreter). ``check``: an AssertionError with the output's tail unless
    it succeeds."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(workdir / "src"), env.get("PYTHONPATH", "")])
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                  if p != os.path.dirname(sys.executable))
    proc = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=workdir, env=env,
                          capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}")
    return proc
