# From the scenes to every figure and table of the supplemental (see README.md).
#
# `snakemake figures --cores 2` builds them all for the sample budget chosen with
# `--config budget=smoke|default|paper`; `snakemake fig06 --cores 2` builds one.


configfile: "config/config.yaml"


include: "workflow/rules/scheduler.smk"
include: "workflow/rules/common.smk"
include: "workflow/rules/scenes.smk"
include: "workflow/rules/renders.smk"
include: "workflow/rules/timing.smk"
include: "workflow/rules/metrics.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/report.smk"


localrules:
    figures,
    claims,


# The default target (Snakemake takes it from the main Snakefile only).
rule figures:
    default_target: True
    input:
        [figure_files(fig) for fig in CATALOGUE],
        table_files(),
        CLAIM_FILES,


# `snakemake claims`: the claims and what they need, no figure drawn
rule claims:
    input:
        CLAIM_FILES,
