# Measurements: for each figure, the table of every render it shows (epsilon_rel per
# sample and timed, under eq. 2's V and the image's, V, the time ratio), as mean and
# standard error over the seeds, each render's seed paired with the reference of the
# same seed; the validation of every render and seed of the DAG against the ground
# truth; and that of every display render against the display's ground truth. Written
# as CSV, Markdown and LaTeX.


localrules:
    figure_table,
    validate,
    validate_display,


MEASURED_FIGURES = [fig for fig, entry in CATALOGUE.items() if entry.renders]


rule figure_table:
    input:
        inputs=lambda w: layout.measured_jobs(PLAN, RESULTS, w.fig),
        code=code("figure_table.py"),
    output:
        csv=report(
            f"{FIGURES}/{{fig}}_{{slug}}.csv",
            category="Tables",
            caption="../report/figure_table.rst",
        ),
        md=f"{FIGURES}/{{fig}}_{{slug}}.md",
        tex=f"{FIGURES}/{{fig}}_{{slug}}.tex",
    log:
        f"{LOGS}/tables/{{fig}}_{{slug}}.log",
    benchmark:
        benchmark("figure_table", "fig", "slug")
    wildcard_constraints:
        fig="|".join(MEASURED_FIGURES),
    conda:
        CONDA
    params:
        rows=lambda w: layout.measured(PLAN, RESULTS, w.fig),
        summarise=True,
        false_alarm_rate=SETTINGS.false_alarm_rate,
    message:
        "Table of {wildcards.fig}: its renders against their reference, timing and ground truth"
    script:
        "../scripts/figure_table.py"


rule validate:
    input:
        inputs=layout.measured_jobs(PLAN, RESULTS, None),
        code=code("figure_table.py"),
    output:
        csv=report(
            f"{FIGURES}/validation.csv",
            category="Tables",
            caption="../report/validation.rst",
        ),
        md=f"{FIGURES}/validation.md",
        tex=f"{FIGURES}/validation.tex",
    log:
        f"{LOGS}/tables/validation.log",
    benchmark:
        benchmark("validate")
    conda:
        CONDA
    params:
        rows=layout.measured(PLAN, RESULTS, None),
        summarise=False,
        false_alarm_rate=SETTINGS.false_alarm_rate,
    message:
        "Validate every render and seed against the ground truth of its scene"
    script:
        "../scripts/figure_table.py"


rule validate_display:
    input:
        inputs=layout.measured_display_jobs(PLAN, RESULTS),
        code=code("figure_table.py"),
    output:
        csv=report(
            f"{FIGURES}/validation_display.csv",
            category="Tables",
            caption="../report/validation.rst",
        ),
        md=f"{FIGURES}/validation_display.md",
        tex=f"{FIGURES}/validation_display.tex",
    log:
        f"{LOGS}/tables/validation_display.log",
    benchmark:
        benchmark("validate_display")
    conda:
        CONDA
    params:
        rows=layout.measured_display(PLAN, RESULTS),
        summarise=False,
        false_alarm_rate=SETTINGS.false_alarm_rate,
    message:
        "Validate every render of the display lattice against its ground truth"
    script:
        "../scripts/figure_table.py"
