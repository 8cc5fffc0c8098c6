"""Why per-sample values differ between hosts of one type: one thing changed at a time.

Question: the same configuration and seed gives bit-identical renders on one host, yet two
default runs on two hosts of one type differ slightly in every V. Is it the thread count,
or the code that Dr.Jit's LLVM backend compiles for the host's CPU (its target and vector
width: 16 lanes with AVX-512, 8 with AVX2)?

    .venv/bin/python benchmarks/studies/llvm_target/study.py [--record]

Each case renders the statue (global learning, K = 4, M = 32, N = 1024, the default
budget's 32² lattice of the 512² film, seed 1) in a fresh process: the host's own target
twice, one thread, and the same host with narrower vectors: on an AVX-512 host (16
lanes) LLVM's generic AVX2 level, x86-64-v3, at 8 lanes; on an AVX2 host (8 lanes) its
own CPU at 4 lanes (Dr.Jit cannot run an SSE4.2-only target: LLVM then emits a global
offset table, which Dr.Jit refuses). It prints eq. 2's V, the image mean and the run's seconds of each (V and mean
relative to the first); ``--record`` writes run.json beside this file from a clean commit.

Answer: run.json (its commit and host), as docs/method.md ("Passes of samples") reads it.
"""

import argparse
import ctypes
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(HERE.parent))
import studies  # noqa: E402  (benchmarks/studies/studies.py)

CASES = {"host target": [], "host target, again": [], "host target, 1 thread": ["--threads", "1"],
         "a narrower target": ["--narrower"]}
# the host's lanes -> the narrower target's cpu (None: the host's own), lanes, and the
# prefixes of the host's features it turns off
NARROWER = {16: (b"x86-64-v3", 8, ("avx512",)), 8: (None, 4, ())}


def render(args: list[str]) -> dict:
    """One case, in this script's own child process (the target is set before any kernel)."""
    out = subprocess.run([sys.executable, __file__, "--case", *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def case(threads: int | None, narrower: bool) -> dict:
    import localbalance  # noqa: F401, I001 (first: it points Dr.Jit at its libLLVM)
    import drjit as dr
    import mitsuba as mi

    mi.set_variant("llvm_ad_rgb")
    lib = ctypes.CDLL(os.path.join(os.path.dirname(dr.__file__), "libdrjit-core.so"))
    cpu, features = lib._Z19jit_llvm_target_cpuv, lib._Z24jit_llvm_target_featuresv
    width = lib._Z21jit_llvm_vector_widthv
    cpu.restype = features.restype = ctypes.c_char_p
    width.restype = ctypes.c_uint32
    if narrower:
        name, lanes, lacks = NARROWER[int(width())]
        kept = ",".join(f if not f[1:].startswith(lacks) else "-" + f[1:] for f in features().decode().split(","))
        lib._Z19jit_llvm_set_targetPKcS0_j(name or cpu(), kept.encode(), lanes)
    from localbalance import backend
    from localbalance.files.scenes import load_scene
    from localbalance.method.run import Configuration, run
    from localbalance.vocabulary import Stat
    scene = load_scene(str(ROOT / "scenes/statue/scene.xml"), (512, 512))
    if threads:
        backend.set_threads(threads)   # after the scene's load (backend.set_threads says why)
    r = run(scene, Configuration(learning="global", iterations=4, learn_spp=32, spp=1024, seed=1, stride=16),
            progress=False)
    return {"target": cpu().decode(), "lanes": int(width()), "V": r.stats[Stat.V],
            "mean_luminance": r.stats[Stat.MEAN_LUMINANCE], "seconds": r.stats[Stat.JOB_CLOCK]}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--record", action="store_true", help="write run.json (needs a clean commit)")
    p.add_argument("--case", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--threads", type=int, help=argparse.SUPPRESS)
    p.add_argument("--narrower", action="store_true", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.case:
        print(json.dumps(case(a.threads, a.narrower)))
        return
    from localbalance.claims.results_doc import commit
    from localbalance.host import machine
    if a.record:
        studies.clean_commit(ROOT)   # exit 2 on a changed tree
    results = {name: render(args) for name, args in CASES.items()}
    first = next(iter(results.values()))
    for r in results.values():
        r["V_relative_difference"] = r["V"] / first["V"] - 1
        r["mean_relative_difference"] = r["mean_luminance"] / first["mean_luminance"] - 1
    record = {"commit": commit(ROOT), "machine": machine(),
              "date": studies.now(),
              "command": "benchmarks/studies/llvm_target/study.py --record", "cases": results}
    print(json.dumps(record, indent=2))
    if a.record:
        (HERE / "run.json").write_text(json.dumps(record, indent=2) + "\n")


if __name__ == "__main__":
    main()
