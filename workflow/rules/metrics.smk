# Measurements: for each figure, the epsilon, epsilon_rel (eq. 2's V and the image's,
# timed and per sample), V and T of every render it shows, as mean and standard error
# over the seeds, each render's seed paired with the reference of the same seed; and
# the validation of every render and seed of the DAG against the ground truth. Written
# as CSV, Markdown and LaTeX.


localrules:
    measure,
    validate,


MEASURED_FIGURES = [fig for fig, entry in CATALOGUE.items() if entry.renders]


rule measure:
    input:
        folders=lambda w: measured_jobs(w.fig),
        code=code("measure.py"),
    output:
        csv=report(
            f"{FIGURES}/{{fig}}_{{slug}}.csv",
            category="Tables",
            caption="../report/measure.rst",
        ),
        md=f"{FIGURES}/{{fig}}_{{slug}}.md",
        tex=f"{FIGURES}/{{fig}}_{{slug}}.tex",
    log:
        f"{LOGS}/tables/{{fig}}_{{slug}}.log",
    wildcard_constraints:
        fig="|".join(MEASURED_FIGURES),
    conda:
        CONDA
    params:
        rows=lambda w: measured_rows(w.fig),
        summarise=True,
        false_alarm_rate=config["validation"]["false_alarm_rate"],
    message:
        "Measure the renders of {wildcards.fig} against their reference and ground truth"
    script:
        "../scripts/measure.py"


rule validate:
    input:
        folders=measured_jobs("validation"),
        code=code("measure.py"),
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
    conda:
        CONDA
    params:
        rows=measured_rows("validation"),
        summarise=False,
        false_alarm_rate=config["validation"]["false_alarm_rate"],
    message:
        "Validate every render and seed against the ground truth of its scene"
    script:
        "../scripts/measure.py"
