# The supplemental's claims, each decided on this run's tables (localbalance.claims, which
# reads the package's data/claims.yaml): the claims' own quantities (the scenes' masks from
# their ground truths, the learned weights over them, their spread over α₀, the clamp;
# localbalance.claims.quantities), the claims table with the report's front-page table
# (localbalance.claims.report), and the record of a run with the generated docs/results.md
# (`snakemake results_doc`, localbalance.claims.results_doc, which writes into docs/ and is
# therefore no part of `figures`).

from localbalance.claims import quantities as claim_reads
from localbalance.claims import report as claim_report
from localbalance.claims import results_doc
from localbalance.claims import spec as claim_spec


localrules:
    claim_quantities,
    claim_table,
    run_record,
    results_doc,


# claims.yaml, as MATERIALS: relative to the working directory where the package lies in it
CLAIMS_YAML = claim_spec.package_path("data/claims.yaml")
CLAIMS_SPEC = claim_spec.load(CLAIMS_YAML)
CLAIMS = claim_spec.resolve(PLAN, CLAIMS_SPEC)
CLAIM_TABLES = claim_reads.figure_tables(PLAN, CLAIMS)
# the committed studies' tables (benchmarks/studies/), read for the claims of their scenes
STUDY_TABLES = claim_reads.study_tables(CLAIMS_SPEC, PLAN, CLAIMS)
# the results doc also shows the film study's table (ε_rel against the film resolution)
RESULTS_TABLES = CLAIM_TABLES + [
    f.stem for f in CATALOGUE.values() if f.kind == "decomposition" and f.renders
]
QUANTITY_PLAN = claim_reads.quantity_plan(PLAN, RESULTS)
CLAIM_FILES = [
    f"{FIGURES}/{claim_report.CLAIMS_STEM}{ext}"
    for ext in (".csv", ".md", ".tex", ".rst")
]


rule claim_quantities:
    input:
        folders=list(QUANTITY_PLAN.jobs),
        groundtruths=[p for s in SCENES for p in GROUNDTRUTHS[s].values()],
        material_ids=list(ID_MAPS.values()),
        code=code("claim_quantities.py"),
    output:
        csv=report(
            f"{FIGURES}/{claim_reads.QUANTITIES_STEM}.csv",
            category="Claims",
            caption="../report/claim_quantities.rst",
        ),
        md=f"{FIGURES}/{claim_reads.QUANTITIES_STEM}.md",
        tex=f"{FIGURES}/{claim_reads.QUANTITIES_STEM}.tex",
    log:
        f"{LOGS}/claims/{claim_reads.QUANTITIES_STEM}.log",
    benchmark:
        benchmark("claim_quantities")
    conda:
        CONDA
    params:
        # in a list: Snakemake's params trigger reads only builtin containers (their repr)
        plan=[QUANTITY_PLAN],
        scenes={
            s: claim_reads.GroundTruths(
                GROUNDTRUTHS[s]["direct"], GROUNDTRUTHS[s]["global"], ID_MAPS[s]
            )
            for s in SCENES
        },
    message:
        "The claims' quantities: masks of the scenes, the weights over them, the clamp"
    script:
        "../scripts/claim_quantities.py"


rule claim_table:
    input:
        tables=[f"{FIGURES}/{stem}.csv" for stem in CLAIM_TABLES],
        quantities=rules.claim_quantities.output.csv,
        validation=f"{FIGURES}/{claim_reads.VALIDATION_STEM}.csv",
        studies=[p for paths in STUDY_TABLES.values() for p in paths.values()],
        claims=CLAIMS_YAML,
        code=code("claims.py"),
    output:
        csv=report(
            f"{FIGURES}/{claim_report.CLAIMS_STEM}.csv",
            category="Claims",
            caption="../report/claims.rst",
        ),
        md=f"{FIGURES}/{claim_report.CLAIMS_STEM}.md",
        tex=f"{FIGURES}/{claim_report.CLAIMS_STEM}.tex",
        rst=f"{FIGURES}/{claim_report.CLAIMS_STEM}.rst",
    log:
        f"{LOGS}/claims/{claim_report.CLAIMS_STEM}.log",
    benchmark:
        benchmark("claim_table")
    conda:
        CONDA
    params:
        # in a list, as claim_quantities' plan
        plan=[PLAN],
        studies=STUDY_TABLES,
    message:
        f"Decide the supplemental's {len(CLAIMS)} claims on the {BUDGET_NAME} budget's tables"
    script:
        "../scripts/claims.py"


rule run_record:
    input:
        lambda wildcards: rules.figures.input,
    output:
        f"{FIGURES}/run.json",
    log:
        f"{LOGS}/claims/run.log",
    message:
        f"Record the {BUDGET_NAME} run: its jobs' times, the machine, the commit"
    run:
        results_doc.write_run_record(
            output[0],
            log[0],
            BUDGET_NAME,
            workflow.persistence,
            [RESULTS, FIGURES],
            f"{FIGURES}/validation.csv",
        )


rule results_doc:
    input:
        claims=rules.claim_table.output.csv,
        quantities=rules.claim_quantities.output.csv,
        run=rules.run_record.output[0],
        tables=[f"{FIGURES}/{stem}.csv" for stem in RESULTS_TABLES],
        code=code("results_doc.py"),
    output:
        doc=results_doc.DOC,
        summary=results_doc.SUMMARY,
        copies=[
            f"{results_doc.INPUTS}/{name}"
            for name in results_doc.input_names(RESULTS_TABLES)
        ],
    log:
        f"{LOGS}/claims/results_doc.log",
    conda:
        CONDA
    message:
        f"Write {{output.doc}} and {{output.summary}} from the {BUDGET_NAME} run's claims and tables"
    script:
        "../scripts/results_doc.py"
