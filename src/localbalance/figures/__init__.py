"""The figures: one module per kind of figure (kinds: what it shows, its plot, its
drawing), what their drawings share (common), the colour map of the weights and the tone
mapping."""
