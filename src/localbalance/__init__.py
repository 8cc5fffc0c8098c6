"""Per-pixel learned MIS balance (Murray et al., EG 2020), as a Mitsuba 3 integrator."""

__version__ = "0.1.0"
