# Snakemake's own process: at most one re-evaluation timer armed at a time, so that its
# main loop does not wake ever more often during a long run; and each job's benchmark
# sampled every second, so that its CPU time counts the whole job
# (localbalance.pipeline.scheduler).

from localbalance.pipeline.scheduler import (
    keep_one_reevaluation_timer,
    sample_benchmarks_often,
)

keep_one_reevaluation_timer()
sample_benchmarks_often()
