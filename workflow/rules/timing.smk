# The timing stage: per scene, one job with the machine to itself re-times, with
# `localbalance time`, every render that a timed figure shows (Figs. 2-4, 6-10, 13 and
# the learners' objective panel, localbalance.pipeline.catalogue) against its reference
# (one run per reference: the scene's, the three strategies', the learners' N), each
# interleaved over the budget's rounds, on the first seed, into timing/{scene}/{reference}.json.
# The tables divide each render's epsilon_rel per sample by its time ratio T/T_ref.


rule timing:
    input:
        folders=timed_jobs,
        code=code("cli"),
    output:
        directory(timing_folder("{scene}")),
    log:
        f"{LOGS}/timing/{{scene}}.log",
    benchmark:
        benchmark("timing", "scene")
    conda:
        CONDA
    threads: lambda wildcards: workflow.cores
    params:
        runs=timing_runs,
    message:
        "Time the renders of {wildcards.scene} side by side, against each of its references"
    shell:
        "THREADS={threads}; mkdir -p {output} && ({params.runs}) > {log} 2>&1"
