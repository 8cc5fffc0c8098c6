"""Learning the weights from the per-pixel sums of learning passes: the sums a pass
computes (sums), the Newton steps (newton), the learners (learners) and their spatial
pooling (pooling). Numpy only: nothing here loads Mitsuba or Dr.Jit at import."""
