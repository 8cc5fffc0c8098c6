"""What the Snakemake pipeline renders and draws: the render names (names) and the plan of
figures and jobs (plan); the content stamps that rerun exactly the jobs whose code changed
(provenance), the claims table (claims), the results document and run record
(results_doc), the cluster jobs' sizes (cluster) and two workarounds in Snakemake's own
process (scheduler). Pure Python: the DAG is built without Mitsuba or Dr.Jit."""
