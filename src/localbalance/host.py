"""The machine a measurement ran on, in words, for every report that records one (the
results doc, the timing stage, the benchmarks): hosts of one model name have differed in
speed by a factor of two, so a time means little without it."""

from __future__ import annotations

import os
import platform


def _cpu() -> str:
    """The processor's model name, on Linux with its family, model and widest vector extension."""
    if not os.path.exists("/proc/cpuinfo"):
        return platform.processor() or platform.machine()
    with open("/proc/cpuinfo", encoding="utf-8") as f:
        first = f.read().split("\n\n", 1)[0]
    cpu = {k.strip(): v.strip() for k, v in (line.split(":", 1) for line in first.splitlines() if ":" in line)}
    flags = cpu.get("flags", "").split()
    vector = next((name for flag, name in (("avx512f", "AVX-512"), ("avx2", "AVX2"), ("avx", "AVX"))
                   if flag in flags), "no AVX")
    model = cpu.get("model name") or platform.processor() or platform.machine()
    if "cpu family" in cpu:
        model += f" (family {cpu['cpu family']}, model {cpu.get('model', '?')}, {vector})"
    return model


def _memory_gib() -> float | None:
    if not os.path.exists("/proc/meminfo"):
        return None
    with open("/proc/meminfo", encoding="utf-8") as f:
        kib = next((int(line.split()[1]) for line in f if line.startswith("MemTotal:")), None)
    return None if kib is None else round(kib / 2**20, 1)


def machine() -> dict:
    """System, processor, the cores this process may use, memory (GiB) and Python; no host name."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {"system": f"{platform.system()} {platform.machine()}", "processor": _cpu(),
            "cores": cores, "memory_gib": _memory_gib(), "python": platform.python_version()}
