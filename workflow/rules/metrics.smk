"""Measurements: for each figure, the epsilon, epsilon_rel, V and T of every render it
shows, with each render's z score against the ground truth; and the validation of
every render of the DAG. Written as CSV, Markdown and LaTeX."""

MEASURED_FIGURES = [fig for fig, entry in CATALOGUE.items() if entry[3]]


def measure_rows(rows):
    """Per-row folders of the measure script: render, its reference, its ground truth."""
    return [
        {
            "scene": scene,
            "name": name,
            "render": render(scene, name),
            "reference": render(scene, reference_name([name])),
            "groundtruth": groundtruth(scene),
        }
        for scene, name in rows
    ]


def measure_inputs(rows):
    """Every folder the rows read, once each."""
    folders = {}
    for row in measure_rows(rows):
        for key in ("render", "reference", "groundtruth"):
            folders.setdefault(row[key], None)
    return list(folders)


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
    wildcard_constraints:
        fig="|".join(MEASURED_FIGURES),
    params:
        rows=lambda w: measure_rows(measured(w.fig)),
        false_alarm_rate=config["validation"]["false_alarm_rate"],
    log:
        f"{LOGS}/tables/{{fig}}_{{slug}}.log",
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
    params:
        rows=measure_rows(all_renders()),
        false_alarm_rate=config["validation"]["false_alarm_rate"],
    log:
        f"{LOGS}/tables/validation.log",
    message:
        "Validate every render against the ground truth of its scene"
    script:
        "../scripts/measure.py"
