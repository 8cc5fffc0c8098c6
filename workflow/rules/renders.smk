# Renders: the ground truth (Mitsuba's path integrator) and every configuration of
# `localbalance render`. Each takes all cores so that no two renders share them and
# pollute each other's timings; the CLI writes its folder whole or not at all.


wildcard_constraints:
    name=RENDER_NAME,
    kind="direct|global",


rule groundtruth:
    input:
        scene="scenes/{scene}/scene.xml",
    output:
        directory(f"{RESULTS}/groundtruth/{{scene}}/{{kind}}"),
    log:
        f"{LOGS}/groundtruth/{{scene}}/{{kind}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/groundtruth/{{scene}}/{{kind}}.tsv"
    conda:
        "../../environment.yml"
    threads: lambda wildcards: workflow.cores
    params:
        cli=LOCALBALANCE,
        spp=PROF["groundtruth_spp"],
        resolution=PROF["resolution"],
        seed=PROF["seeds"]["groundtruth"],
        variant=config["variant"],
        max_depth=lambda w: 2 if w.kind == "direct" else PROF["max_depth"],
    message:
        "Ground truth of {wildcards.scene}, {wildcards.kind} illumination, {params.spp} spp"
    shell:
        "{params.cli} groundtruth {input.scene} --out {output} --spp {params.spp} "
        "--max-depth {params.max_depth} --resolution {params.resolution} "
        "--seed {params.seed} --variant {params.variant} --threads {threads} > {log} 2>&1"


rule render:
    input:
        scene="scenes/{scene}/scene.xml",
    output:
        directory(f"{RESULTS}/renders/{{scene}}/{{name}}"),
    log:
        f"{LOGS}/renders/{{scene}}/{{name}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/renders/{{scene}}/{{name}}.tsv"
    conda:
        "../../environment.yml"
    threads: lambda wildcards: workflow.cores
    params:
        cli=LOCALBALANCE,
        config=lambda w: parse_render_name(w.name),
        spp=PROF["spp"],
        resolution=PROF["resolution"],
        max_depth=PROF["max_depth"],
        seed=PROF["seeds"]["render"],
        variant=config["variant"],
    message:
        "Render {wildcards.scene} {wildcards.name}, {params.spp} spp"
    shell:
        "{params.cli} render {input.scene} --out {output} {params.config} "
        "--spp {params.spp} --resolution {params.resolution} --max-depth {params.max_depth} "
        "--seed {params.seed} --variant {params.variant} --threads {threads} > {log} 2>&1"
