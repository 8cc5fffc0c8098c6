# Figures as PDF and PNG, figures/BUDGET/figNN_slug.{pdf,png}: one plotting rule per
# kind of figure (localbalance.figures.kinds.FIGURE_KINDS: its module
# localbalance/figures/kinds/<kind>.py, through workflow/scripts/plot.py, its report
# caption workflow/report/<kind>.rst) and one target rule per figure (fig01 ...); the
# Snakefile's `figures` (the default target) asks for them all. Each plotting rule
# takes the content stamps of the package modules its script and its kind's module
# import, so that a change of drawing code reruns the plots and never a render. The
# kinds' modules import matplotlib only where they draw: the DAG build loads none.

from snakemake.exceptions import WorkflowError

from localbalance.figures import kinds

for _fig in CATALOGUE:

    rule:
        name:
            _fig
        input:
            figure_files(_fig),
        localrule: True


def plot_inputs(w):
    """A figure's code (plot.py and its kind's module, which plot.py imports by name), table,
    the series folders it draws from (the display's where it draws pictures), and its
    scenes' ground truths and material ids (the display's)."""
    fig = CATALOGUE[w.fig]
    inputs = {"code": code("plot.py", f"figures.kinds.{fig.kind}")}
    if fig.renders:
        inputs["table"] = f"{FIGURES}/{fig.stem}.csv"
        inputs["folders"] = picture_jobs(w.fig) if fig.display else shown_jobs(w.fig)
    if fig.kind == "scenes":
        inputs["groundtruths"] = [
            p for s in SCENES for p in PICTURE_GROUNDTRUTHS[s].values()
        ]
        inputs["ids"] = list(PICTURE_ID_MAPS.values())
    return inputs


GROUNDTRUTHS = {s: {k: groundtruth(s, k) for k in ILLUMINATIONS} for s in SCENES}
PICTURE_GROUNDTRUTHS = {
    s: {k: groundtruth(s, k, display=True) for k in ILLUMINATIONS} for s in SCENES
}


def figure_output(kind):
    """The files of a plotting rule, one per extension of its kind's FILES: the PDF, and
    the others (PNG, GIF) into the HTML report."""
    stem = f"{FIGURES}/{{fig}}_{{slug}}"
    files = {ext: f"{stem}.{ext}" for ext in kinds.kind(kind).FILES}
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


# Every parameter a plot may take; a plotting rule passes those its plot names
# (localbalance.figures.kinds.parameters).
PLOT_PARAMETERS = {
    "shown": lambda w: shown(w.fig) if CATALOGUE[w.fig].renders else {},
    "pictures": lambda w: pictures(w.fig),
    "scenes": SCENES,
    "exposure": {s: SETTINGS.scene_settings[s].exposure for s in SCENES},
    "groundtruths": PICTURE_GROUNDTRUTHS,
    "material_ids": PICTURE_ID_MAPS,
    "ceiling": lambda w: CATALOGUE[w.fig].ceiling,
    "films": lambda w: CATALOGUE[w.fig].films,
}


def plot_parameters(kind):
    """The params of the plotting rule of ``kind``, the parameters its plot takes."""
    names = kinds.parameters(kind)
    unknown = [n for n in names if n not in PLOT_PARAMETERS]
    if unknown:
        raise WorkflowError(
            f"the plot of {kind} takes {', '.join(unknown)}, which figures.smk does not "
            f"provide; provided: {', '.join(PLOT_PARAMETERS)}"
        )
    return {n: PLOT_PARAMETERS[n] for n in names}


for _kind in kinds.FIGURE_KINDS:

    rule:
        name:
            f"plot_{_kind}"
        input:
            unpack(plot_inputs),
        output:
            **figure_output(_kind),
        log:
            f"{LOGS}/figures/{{fig}}_{{slug}}.log",
        benchmark:
            benchmark(f"plot_{_kind}", "fig", "slug")
        wildcard_constraints:
            fig="|".join(f for f, e in CATALOGUE.items() if e.kind == _kind) or "^$",
        localrule: True
        conda:
            CONDA
        params:
            **plot_parameters(_kind),
        message:
            f"Plot {{wildcards.fig}}: {kinds.kind(_kind).DRAWS}"
        script:
            "../scripts/plot.py"
