# The HTML report (`snakemake --report report.html`): every figure and table is
# annotated with report() where its rule is defined; this file gives the front page.


report: "../report/workflow.rst"
