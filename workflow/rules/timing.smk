# The timing stage: per scene and reference, one job with the machine to itself re-times,
# with `localbalance time`, every render that a timed figure shows (Figs. 2-4, 6-10, 13
# and the learners' objective panel, localbalance.pipeline.catalogue) against that
# reference, interleaved over the budget's rounds, on the first seed. The tables divide
# each render's epsilon_rel per sample by its time ratio T/T_ref.


wildcard_constraints:
    reference=r"s[0-9]+-none(-N[0-9]+)?(-f[0-9]+)?",


rule timing:
    input:
        folders=timed_jobs,
        code=code("cli"),
    output:
        timing_file("{scene}", "{reference}"),
    log:
        f"{LOGS}/timing/{{scene}}/{{reference}}.log",
    benchmark:
        benchmark("timing", "scene", "reference")
    conda:
        CONDA
    threads: lambda wildcards: workflow.cores
    params:
        cli=LOCALBALANCE,
        folders=lambda w: shlex.join(timed_folders(w)),
        rounds=BUDGET["timing"]["rounds"],
        render_spp=(
            f"--render-spp {BUDGET['timing']['render_spp']}"
            if "render_spp" in BUDGET["timing"]
            else ""
        ),
    message:
        "Time the renders of {wildcards.scene} against {wildcards.reference}, {params.rounds} rounds"
    shell:
        "{params.cli} time {params.folders} --rounds {params.rounds} {params.render_spp} "
        "--threads {threads} --out {output} > {log} 2>&1"
