# The timing stage: `localbalance time` re-times, with the machine to itself, every render
# that a timed figure shows (the curves, renders and three-strategy figures and the
# learners' objective panel, localbalance.pipeline.plan) against its reference, interleaved over the budget's
# rounds, on the first seed. One job per unit: the renders of one scene timed against one
# reference by the same figures (timing/{scene}/{reference}.{figures}.json), so that one
# figure needs only its own units and the full run times each render once. The tables
# divide each render's epsilon_rel per sample by its time ratio T/T_ref.


rule timing:
    input:
        folders=timed_jobs,
        code=code("cli"),
    output:
        timing_file("{scene}", "{unit}"),
    log:
        f"{LOGS}/timing/{{scene}}/{{unit}}.log",
    benchmark:
        benchmark("timing", "scene", "unit")
    wildcard_constraints:
        unit="|".join(re.escape(u) for _, u in PLAN.timings) or "^$",
    conda:
        CONDA
    threads: lambda wildcards: workflow.cores
    params:
        cli=LOCALBALANCE,
        run=timing_run,
    message:
        "Time {wildcards.scene}'s renders of {wildcards.unit} side by side"
    shell:
        "{params.cli} time {params.run} --out {output} --threads {threads} > {log} 2>&1"
