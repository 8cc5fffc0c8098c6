# Renders: the ground truth (Mitsuba's path integrator) and, per scene and seed, every
# series of `localbalance render`: a reference, or one learning run that renders each K
# the figures ask of it into K{K}/ (localbalance.pipeline.names). The series of one
# batch group (the learners' figure, the film study) render together, per scene and
# seed, in one `localbalance batch` process into renders/{scene}/seed{seed}/{group}/. The
# pictures' renders and ground truths are on the budget's display lattice, in display/
# and groundtruth/{scene}/display/ (one seed; the configuration of the figure's numbers).
# Each job takes `render_threads` cores (default all, so that no two renders share
# them); the CLI writes its folders whole or not at all.


wildcard_constraints:
    tree="renders|display",
    series=SERIES_NAME,
    group="|".join(BATCH_GROUPS),
    illumination="|".join(ILLUMINATIONS),
    film="[0-9]+",
    seed="[0-9]+",


GROUNDTRUTH = (
    "{params.cli} groundtruth {input.scene} --out {output} --spp {params.spp} "
    "--max-depth {params.max_depth} --resolution {params.resolution} --stride {params.stride} "
    "--seed {params.seed} --variant {params.variant} --threads {threads} > {log} 2>&1"
)


rule groundtruth:
    input:
        scene="scenes/{scene}/scene.xml",
        code=code("cli"),
    output:
        directory(f"{RESULTS}/groundtruth/{{scene}}/{{lattice}}{{illumination}}"),
    log:
        f"{LOGS}/groundtruth/{{scene}}/{{lattice}}{{illumination}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/groundtruth/{{scene}}/{{lattice}}{{illumination}}.tsv"
    wildcard_constraints:
        lattice="(display/)?",
    conda:
        CONDA
    threads: render_threads
    params:
        cli=LOCALBALANCE,
        spp=lambda w: (PLAN.display if w.lattice else BUDGET).groundtruth_spp,
        resolution=BUDGET.resolution,
        stride=lambda w: (PLAN.display if w.lattice else BUDGET).stride,
        seed=BUDGET.seeds.groundtruth,
        variant=SETTINGS.variant,
        max_depth=lambda w: 2 if w.illumination == "direct" else BUDGET.max_depth,
    message:
        "Ground truth of {wildcards.scene} ({wildcards.lattice}{wildcards.illumination} illumination), {params.spp} spp"
    shell:
        GROUNDTRUTH


# The film study's renders of another film than the budget's are validated on their own lattice
rule groundtruth_film:
    input:
        scene="scenes/{scene}/scene.xml",
        code=code("cli"),
    output:
        directory(groundtruth("{scene}", "global", "{film}")),
    log:
        f"{LOGS}/groundtruth/{{scene}}/f{{film}}/global.log",
    benchmark:
        benchmark("groundtruth_film", "scene", "film")
    conda:
        CONDA
    threads: render_threads
    params:
        cli=LOCALBALANCE,
        spp=BUDGET.film_groundtruth_spp,
        resolution="{film}",
        stride=lambda w: BUDGET.film_stride(int(w.film)),
        seed=BUDGET.seeds.groundtruth,
        variant=SETTINGS.variant,
        max_depth=BUDGET.max_depth,
    message:
        "Ground truth of {wildcards.scene} on the lattice of a {wildcards.film}^2 film, {params.spp} spp"
    shell:
        GROUNDTRUTH


rule render:
    input:
        scene="scenes/{scene}/scene.xml",
        code=code("cli"),
    output:
        directory(f"{RESULTS}/{{tree}}/{{scene}}/seed{{seed}}/{{series}}"),
    log:
        f"{LOGS}/{{tree}}/{{scene}}/seed{{seed}}/{{series}}.log",
    benchmark:
        benchmark("render", "tree", "scene", "seed", "series")
    conda:
        CONDA
    threads: render_threads
    params:
        cli=LOCALBALANCE,
        config=series_arguments,
        out=lambda w: series_out(
            f"{RESULTS}/{w.tree}/{w.scene}/seed{w.seed}/{w.series}", w.series
        ),
        variant=SETTINGS.variant,
    message:
        "Render {wildcards.scene} {wildcards.series}, seed {wildcards.seed} ({wildcards.tree})"
    shell:
        "{params.cli} render {input.scene} --out {params.out} {params.config} "
        "--seed {wildcards.seed} --variant {params.variant} --threads {threads} > {log} 2>&1"


rule render_batch:
    input:
        scene="scenes/{scene}/scene.xml",
        code=code("cli"),
    output:
        directory(f"{RESULTS}/{{tree}}/{{scene}}/seed{{seed}}/{{group}}"),
    log:
        f"{LOGS}/{{tree}}/{{scene}}/seed{{seed}}/{{group}}.log",
    benchmark:
        benchmark("render_batch", "tree", "scene", "seed", "group")
    conda:
        CONDA
    threads: render_threads
    params:
        cli=LOCALBALANCE,
        series=batch_series,
        variant=SETTINGS.variant,
    message:
        "Render {wildcards.scene} seed {wildcards.seed}: the series of the {wildcards.group} batch ({wildcards.tree})"
    shell:
        "{params.cli} batch {input.scene} {params.series} "
        "--seed {wildcards.seed} --variant {params.variant} --threads {threads} > {log} 2>&1"
