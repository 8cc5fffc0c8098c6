"""Figures as PDF and PNG, figures/PROFILE/figNN_slug.{pdf,png}: one plotting rule per
kind of figure, one target rule per figure (fig01 ...), and `figures` for all.
Each plotting rule lists the package modules it draws with, so that a change of
drawing code reruns the plots and never a render."""

PLOT_CODE = [f"{PACKAGE}/{m}.py" for m in ("figures", "colormap", "tonemap")]


def figures_of(kind):
    """Wildcard constraint matching the figures of one kind."""
    return "|".join(f for f, entry in CATALOGUE.items() if entry[1] == kind) or "^$"


def figure_files(fig):
    """The files a figure's target rule asks for: drawing, its data table, its GIF."""
    stem = figure_stem(fig)
    files = [f"{stem}.pdf", f"{stem}.png"]
    if CATALOGUE[fig][3]:
        files += [f"{stem}.csv", f"{stem}.md", f"{stem}.tex"]
    if CATALOGUE[fig][1] == "convergence":
        files.append(f"{stem}.gif")
    return files


def figure_output(caption):
    """PDF and PNG outputs of a plotting rule; the PNG goes into the HTML report."""
    return {
        "pdf": f"{FIGURES}/{{fig}}_{{slug}}.pdf",
        "png": report(
            f"{FIGURES}/{{fig}}_{{slug}}.png",
            category="Figures",
            subcategory="{fig}",
            caption=f"../report/{caption}.rst",
        ),
    }


def shown_folders(w):
    """Render folders a comparison-style figure draws: each scene's reference first."""
    return [render(scene, name) for scene, name in measured(w.fig)]


localrules:
    figures,
    plot_scenes,
    plot_colormap,
    plot_curves,
    plot_comparison,
    plot_convergence,
    plot_maps,


rule figures:
    default_target: True
    input:
        [figure_files(fig) for fig in CATALOGUE],
        rules.tables.input,


for _fig in CATALOGUE:

    rule:
        name:
            _fig
        localrule: True
        input:
            figure_files(_fig),


rule plot_scenes:
    input:
        direct=[groundtruth(s, "direct") for s in SCENES],
        full=[groundtruth(s, "global") for s in SCENES],
        ids=[f"{RESULTS}/scenes/{s}/material_ids.npy" for s in SCENES],
        materials="config/materials.yaml",
        code=PLOT_CODE,
    output:
        **figure_output("fig01"),
    wildcard_constraints:
        fig=figures_of("scenes"),
    params:
        scenes=SCENES,
        exposure=config["exposure"],
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    message:
        "Plot {wildcards.fig}: material maps, direct and global illumination"
    script:
        "../scripts/plot_scenes.py"


rule plot_colormap:
    input:
        code=PLOT_CODE,
    output:
        **figure_output("fig05"),
    wildcard_constraints:
        fig=figures_of("colormap"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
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
    wildcard_constraints:
        fig=figures_of("curves"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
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
    wildcard_constraints:
        fig=figures_of("comparison"),
    params:
        exposure=config["exposure"],
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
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
    wildcard_constraints:
        fig=figures_of("convergence"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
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
    wildcard_constraints:
        fig=figures_of("maps"),
    log:
        f"{LOGS}/figures/{{fig}}_{{slug}}.log",
    message:
        "Plot {wildcards.fig}: per-pixel relative efficiency maps"
    script:
        "../scripts/plot_maps.py"
