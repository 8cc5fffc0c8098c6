"""Two workarounds in Snakemake 9's own process: its job scheduler, whose main loop wakes
ever more often during a long run and takes CPU time from the renders; and its benchmark
files, whose CPU time leaves out up to a job's last 30 s (``sample_benchmarks_often``).

After each pass, ``JobScheduler.schedule`` arms a new one-second ``threading.Timer``
(``_schedule_reevalutation``, the re-evaluation of the job-rate limiter,
``--max-jobs-per-timespan``, 100/1s by default). When that timer fires, it wakes the
loop, and the loop arms another timer. Every other wake-up, such as each finished job,
starts one more such chain, and no chain ever stops. So N jobs into a run the loop wakes
about N times a second, and each pass stats the inputs of every ready job. In the
default run, with 131 jobs, Snakemake's own process took 16-23 % of one core
(`docs/pipeline.md`, "Snakemake's scheduler").

``keep_one_reevaluation_timer`` lets at most one armed timer wait at a time. The loop
then wakes once per timespan, plus once per event, which is all that the limiter needs.
The timers are daemon threads, so that a pending one does not hold the process open at
the end.
"""

from __future__ import annotations

import threading
import time
import warnings


def keep_one_reevaluation_timer() -> None:
    """Replace ``JobScheduler._schedule_reevalutation`` of the running Snakemake by one
    that arms a timer only where none fires sooner; idempotent.

    Where this Snakemake has no method by that name, it warns and changes nothing: the
    results do not depend on it, only the run's speed (see whether that release fixed
    the timer chains; tests/pipeline/test_scheduler.py says).
    """
    from snakemake.scheduling.job_scheduler import JobScheduler

    original = getattr(JobScheduler, "_schedule_reevalutation", None)
    if original is None:
        warnings.warn("localbalance.pipeline.scheduler: this Snakemake's JobScheduler has no "
                      "_schedule_reevalutation (the workaround is written for Snakemake 9.27); left as it is")
        return
    if getattr(original, "keeps_one_timer", False):
        return
    lock = threading.Lock()

    def _schedule_reevalutation(self, delay: float) -> None:
        deadline = time.monotonic() + delay
        with lock:
            armed = getattr(self, "_reevaluation_deadline", None)
            if armed is not None and time.monotonic() < armed <= deadline:
                return  # a timer that has not fired yet wakes the loop no later
            self._reevaluation_deadline = deadline
        timer = threading.Timer(delay, self._open_jobs.release)
        timer.daemon = True
        timer.start()

    _schedule_reevalutation.keeps_one_timer = True
    JobScheduler._schedule_reevalutation = _schedule_reevalutation


# ----------------------------------------------------------------------- benchmark sampling

#: Seconds between two samples of a job's CPU time in its Snakemake benchmark file.
BENCHMARK_SAMPLE_S = 1.0


def sample_benchmarks_often(seconds: float = BENCHMARK_SAMPLE_S) -> None:
    """Let Snakemake's benchmark of a job sample its process tree every ``seconds``;
    idempotent.

    Snakemake 9 samples every 0.5 s for the first 15 s of a job, then every 30 s, and its
    ``cpu_time`` is the CPU seconds seen at the last sample: a job's last 30 s are lost
    whole. A 32 s render that kept both cores busy (63 s of CPU, by the kernel's count)
    was written as 29.8 CPU s, 0.93 of a core. Sampling every second loses at most the
    last second. ``shell:`` jobs call ``benchmarked(pid, record)`` with its default
    interval, which this replaces; where the function is not there, it warns.
    """
    import snakemake.benchmark as benchmark

    benchmarked = getattr(getattr(benchmark, "benchmarked", None), "__wrapped__", None)
    if benchmarked is None or benchmarked.__defaults__ is None or len(benchmarked.__defaults__) != 3:
        warnings.warn("localbalance.pipeline.scheduler: this Snakemake's benchmarked() is not the "
                      "(pid, benchmark_record, interval) of Snakemake 9.27; its sampling is left as it is")
        return
    benchmarked.__defaults__ = (*benchmarked.__defaults__[:2], seconds)
