"""What the Snakemake pipeline renders and draws (catalogue), the tables it writes (tables)
and the content stamps that rerun exactly the jobs whose code changed (provenance).
Pure Python: the DAG is built without Mitsuba or Dr.Jit."""
