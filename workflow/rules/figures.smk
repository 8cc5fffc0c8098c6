# Figures as PDF and PNG, figures/BUDGET/figNN_slug.{pdf,png}: one plotting rule per
# kind of figure of localbalance.pipeline.catalogue and one target rule per figure (fig01 ...);
# the Snakefile's `figures` (the default target) asks for them all. Each plotting rule
# takes the content stamps of the package modules its script imports, so that a change
# of drawing code reruns the plots and never a render.

# kind -> what its plot shows (drawn by localbalance.figures.plots.<kind>, through
# workflow/scripts/plot.py; its report caption is workflow/report/<kind>.rst)
PLOTS = {
    "scenes": "material maps, direct and global illumination",
    "colormap": "the colour map of the weights",
    "curves": "relative efficiency per iteration, mean and interval over the seeds",
    "comparison": "images, weight maps, epsilon_rel, V and T",
    "convergence": "convergence from every alpha0, and its animation",
    "maps": "per-pixel relative efficiency maps",
    "decomposition": "eq. 2's variance against the image's",
    "learners": "the learners against Newton and the converged ceiling",
}


for _fig in CATALOGUE:

    rule:
        name:
            _fig
        input:
            figure_files(_fig),
        localrule: True


def plot_inputs(w):
    """A figure's table, the series folders it draws from, and its scenes' ground truths."""
    fig = CATALOGUE[w.fig]
    inputs = {"code": code("plot.py")}
    if fig.renders:
        inputs["table"] = f"{FIGURES}/{fig.stem}.csv"
        inputs["folders"] = shown_jobs(w.fig)
    if fig.kind == "scenes":
        inputs["groundtruths"] = [p for s in SCENES for p in GROUNDTRUTHS[s].values()]
        inputs["ids"] = list(MATERIAL_IDS.values())
    return inputs


GROUNDTRUTHS = {s: {k: groundtruth(s, k) for k in ("direct", "global")} for s in SCENES}
MATERIAL_IDS = {s: f"{RESULTS}/scenes/{s}/material_ids.npy" for s in SCENES}


def figure_output(kind):
    """PDF, PNG (into the HTML report) and, for the convergence, GIF of a plotting rule."""
    stem = f"{FIGURES}/{{fig}}_{{slug}}"
    files = {"pdf": f"{stem}.pdf", "png": f"{stem}.png"}
    if kind == "convergence":
        files["gif"] = f"{stem}.gif"
    return {
        key: (
            path
            if key == "pdf"
            else report(
                path,
                category="Figures",
                subcategory="{fig}",
                caption=f"../report/{kind}.rst",
            )
        )
        for key, path in files.items()
    }


for _kind, _what in PLOTS.items():

    rule:
        name:
            f"plot_{_kind}"
        input:
            unpack(plot_inputs),
        output:
            **figure_output(_kind),
        log:
            f"{LOGS}/figures/{{fig}}_{{slug}}.log",
        wildcard_constraints:
            fig="|".join(f for f, e in CATALOGUE.items() if e.kind == _kind) or "^$",
        localrule: True
        conda:
            CONDA
        params:
            shown=lambda w: shown(w.fig) if CATALOGUE[w.fig].renders else {},
            scenes=SCENES,
            exposure={
                s: config["scene_settings"][s].get("exposure", 0.0) for s in SCENES
            },
            groundtruths=GROUNDTRUTHS,
            material_ids=MATERIAL_IDS,
        message:
            f"Plot {{wildcards.fig}}: {_what}"
        script:
            "../scripts/plot.py"
