"""The method as a Mitsuba 3 integrator: the per-pixel weighted mixture at the primary hit
(integrator), passes of samples over the pixels (passes), one configuration from
learning to measured result (run), several series of one scene in one process (batch),
the clock as ratios side by side (timing) and a progress line (progress). Needs Mitsuba
with a JIT variant set."""
