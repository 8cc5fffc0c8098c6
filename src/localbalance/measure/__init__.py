"""Measurements of renders: the per-pixel variances and efficiencies (metrics), the rows
of the tables, relative to a reference and checked against a ground truth (analysis), their
standard errors over the seeds read pixel by pixel (replication), the
tables' columns (columns); the claims' quantities over masks of pixels are
localbalance.claims.quantities. Numpy, and OpenEXR to read render folders: no Mitsuba."""
