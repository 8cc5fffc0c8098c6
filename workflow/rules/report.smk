# The HTML report (`snakemake --report report.html`): every figure and table is
# annotated with report() where its rule is defined; this file gives the front page,
# which opens on the claims table (written by the rule claim_table, claims.smk).


report: "../report/workflow.rst"
