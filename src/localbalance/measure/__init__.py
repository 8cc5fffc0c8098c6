"""Measurements of renders: the per-pixel variances and efficiencies (metrics), and the
rows of the tables, relative to a reference and checked against a ground truth (analysis).
Numpy only."""
