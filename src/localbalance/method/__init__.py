"""The method as a Mitsuba 3 integrator: the per-pixel weighted mixture at the primary hit
(integrator), passes of samples over the pixels (passes), and one configuration from
learning to measured result (run). Needs Mitsuba with a JIT variant set."""
