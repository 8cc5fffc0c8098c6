"""What the project reads and writes: render folders (outputs), EXR images (exr), files
written whole or not at all (atomic), tables as CSV, Markdown and LaTeX (tables), Mitsuba
scene files (scenes), Table 1's materials (materials) and material-id maps (matid)."""
