"""The supplemental's claims, decided on the tables of a run (the package's
data/claims.yaml says how each is read and decided):

- ``units``: a claim's value written in its unit;
- ``spec``: the claims file, checked against data/claims.schema.yaml; its names (verdicts,
  tables, keys, units) and its claims resolved for a configuration (``Claim``, ``Quantity``);
- ``quantities``: what the claims read: the figure and study tables, and the claims' own
  quantities table (the scenes' masks from their ground truths, the weights over them);
- ``reading``: a quantity read from its table (a best chosen on the first seed);
- ``printed``: the supplemental's value of a row, from the numbers it prints;
- ``decide``: the verdict, the claims table's rows (``ClaimRow``) with their causes, and
  their tally;
- ``report``: the claims table's and quantities table's columns and captions, the
  report's front page, ``write_claims``;
- ``results_doc``: the record of a run, and docs/results.md and docs/summary.md from it.

The modules import in that order (none imports a later one).
"""
