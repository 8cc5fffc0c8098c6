# Figures as PDF and PNG, figures/PROFILE/figNN_slug.{pdf,png}: one plotting rule per
# kind of figure and one target rule per figure (fig01 ...); the Snakefile's `figures`
# (the default target) asks for them all.
# Each plotting rule lists the package modules it draws with, so that a change of
# drawing code reruns the plots and never a render.


localrules:
    plot_scenes,
    plot_colormap,
    plot_curves,
    plot_comparison,
    plot_convergence,
    plot_maps,


for _fig in CATALOGUE:

    rule:
        name:
            _fig
        input:
            figure_files(_fig),
        localrule: True


rule plot_scenes:
    input:
        direct=[groundtruth(s, "direct") for s in SCENES],
        full=[groundtruth(s, "global") for s in SCENES],
        ids=[f"{RESULTS}/scenes/{s}/material_ids.npy" for s in SCENES],
        materials="config/materials.yaml",
        code=PLOT_CODE,
    output:
        **figure_output("fig01"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    wildcard_constraints:
        fig=figures_of("scenes"),
    conda:
        "../../environment.yml"
    params:
        scenes=SCENES,
        exposure=config["exposure"],
    message:
        "Plot {wildcards.fig}: material maps, direct and global illumination"
    script:
        "../scripts/plot_scenes.py"


rule plot_colormap:
    input:
        code=PLOT_CODE,
    output:
        **figure_output("fig05"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    wildcard_constraints:
        fig=figures_of("colormap"),
    conda:
        "../../environment.yml"
    message:
        "Plot {wildcards.fig}: the colour map of the weights"
    script:
        "../scripts/plot_colormap.py"


rule plot_curves:
    input:
        table=f"{FIGURES}/{{fig}}_{{slug}}.csv",
        code=PLOT_CODE,
    output:
        **figure_output("curves"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    wildcard_constraints:
        fig=figures_of("curves"),
    conda:
        "../../environment.yml"
    message:
        "Plot {wildcards.fig}: relative efficiency per iteration"
    script:
        "../scripts/plot_curves.py"


rule plot_comparison:
    input:
        table=f"{FIGURES}/{{fig}}_{{slug}}.csv",
        folders=shown_folders,
        code=PLOT_CODE,
    output:
        **figure_output("comparison"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    wildcard_constraints:
        fig=figures_of("comparison"),
    conda:
        "../../environment.yml"
    params:
        exposure=config["exposure"],
    message:
        "Plot {wildcards.fig}: images, weight maps, epsilon_rel, V and T"
    script:
        "../scripts/plot_comparison.py"


rule plot_convergence:
    input:
        table=f"{FIGURES}/{{fig}}_{{slug}}.csv",
        folders=shown_folders,
        code=PLOT_CODE,
    output:
        **figure_output("fig11"),
        gif=report(
            f"{FIGURES}/{{fig}}_{{slug}}.gif",
            category="Figures",
            subcategory="{fig}",
            caption="../report/fig11.rst",
        ),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    wildcard_constraints:
        fig=figures_of("convergence"),
    conda:
        "../../environment.yml"
    message:
        "Plot {wildcards.fig}: convergence from every alpha0, and its animation"
    script:
        "../scripts/plot_convergence.py"


rule plot_maps:
    input:
        table=f"{FIGURES}/{{fig}}_{{slug}}.csv",
        folders=shown_folders,
        code=PLOT_CODE,
    output:
        **figure_output("fig12"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    wildcard_constraints:
        fig=figures_of("maps"),
    conda:
        "../../environment.yml"
    message:
        "Plot {wildcards.fig}: per-pixel relative efficiency maps"
    script:
        "../scripts/plot_maps.py"
