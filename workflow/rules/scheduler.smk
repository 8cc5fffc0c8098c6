# Snakemake's own main loop: at most one re-evaluation timer armed at a time, so that it
# does not wake ever more often during a long run (localbalance.pipeline.scheduler).

from localbalance.pipeline.scheduler import keep_one_reevaluation_timer

keep_one_reevaluation_timer()
