# Measurements: for each figure, the epsilon, epsilon_rel, V and T of every render it
# shows, with each render's z score against the ground truth; and the validation of
# every render of the DAG. Written as CSV, Markdown and LaTeX.


localrules:
    measure,
    validate,


rule measure:
    input:
        folders=lambda w: measure_inputs(measured(w.fig)),
        code=[f"{PACKAGE}/analysis.py", f"{PACKAGE}/tables.py"],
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
        "../../environment.yml"
    params:
        rows=lambda w: measure_rows(measured(w.fig)),
        false_alarm_rate=config["validation"]["false_alarm_rate"],
    message:
        "Measure the renders of {wildcards.fig} against their reference and ground truth"
    script:
        "../scripts/measure.py"


rule validate:
    input:
        folders=measure_inputs(all_renders()),
        code=[f"{PACKAGE}/analysis.py", f"{PACKAGE}/tables.py"],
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
        "../../environment.yml"
    params:
        rows=measure_rows(all_renders()),
        false_alarm_rate=config["validation"]["false_alarm_rate"],
    message:
        "Validate every render against the ground truth of its scene"
    script:
        "../scripts/measure.py"
