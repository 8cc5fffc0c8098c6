# Renders: the ground truth (Mitsuba's path integrator) and, per scene and seed, every
# series of `localbalance render`: a reference, or one learning run that renders each K
# the figures ask of it into K{K}/ (localbalance.pipeline.catalogue). Each job takes all cores so that no
# two renders share them and pollute each other's timings; the CLI writes its folders
# whole or not at all.


wildcard_constraints:
    series=catalogue.SERIES_NAME,
    kind="direct|global",
    seed="[0-9]+",


rule groundtruth:
    input:
        scene="scenes/{scene}/scene.xml",
        code=code("cli"),
    output:
        directory(f"{RESULTS}/groundtruth/{{scene}}/{{kind}}"),
    log:
        f"{LOGS}/groundtruth/{{scene}}/{{kind}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/groundtruth/{{scene}}/{{kind}}.tsv"
    conda:
        CONDA
    threads: lambda wildcards: workflow.cores
    params:
        cli=LOCALBALANCE,
        spp=BUDGET["groundtruth_spp"],
        resolution=BUDGET["resolution"],
        seed=BUDGET["seeds"]["groundtruth"],
        variant=config["variant"],
        max_depth=lambda w: 2 if w.kind == "direct" else BUDGET["max_depth"],
    message:
        "Ground truth of {wildcards.scene}, {wildcards.kind} illumination, {params.spp} spp"
    shell:
        "{params.cli} groundtruth {input.scene} --out {output} --spp {params.spp} "
        "--max-depth {params.max_depth} --resolution {params.resolution} "
        "--seed {params.seed} --variant {params.variant} --threads {threads} > {log} 2>&1"


rule render:
    input:
        scene="scenes/{scene}/scene.xml",
        code=code("cli"),
    output:
        directory(f"{RESULTS}/renders/{{scene}}/seed{{seed}}/{{series}}"),
    log:
        f"{LOGS}/renders/{{scene}}/seed{{seed}}/{{series}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/renders/{{scene}}/seed{{seed}}/{{series}}.tsv"
    conda:
        CONDA
    threads: lambda wildcards: workflow.cores
    params:
        cli=LOCALBALANCE,
        config=lambda w: " ".join(catalogue.cli_arguments(w.series, SERIES_ITERATIONS)),
        out=lambda w, output: (
            output[0] if w.series.endswith("-none") else f"{output[0]}/K{{K}}"
        ),
        spp=BUDGET["spp"],
        resolution=BUDGET["resolution"],
        max_depth=BUDGET["max_depth"],
        variant=config["variant"],
    message:
        "Render {wildcards.scene} {wildcards.series}, seed {wildcards.seed}, {params.spp} spp"
    shell:
        "{params.cli} render {input.scene} --out {params.out} {params.config} "
        "--spp {params.spp} --resolution {params.resolution} --max-depth {params.max_depth} "
        "--seed {wildcards.seed} --variant {params.variant} --threads {threads} > {log} 2>&1"
