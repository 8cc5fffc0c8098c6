"""The figures: one drawing per figure (draw), one entry point per kind of figure that the
plotting rules call (plots), the colour map of the weights and the tone mapping."""
