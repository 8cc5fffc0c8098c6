"""What the Snakemake pipeline renders and draws: the configuration (settings) and its
budgets (budget), the render names (names), the figure catalogue (catalogue), the jobs
(plan) and where their files are (layout); the content stamps that rerun exactly the
jobs whose code changed (provenance), the cluster jobs' sizes (cluster) and two
workarounds in Snakemake's own process (scheduler); the claims, the results document and
the run record are localbalance.claims. Pure Python: the DAG is built without Mitsuba or
Dr.Jit."""
