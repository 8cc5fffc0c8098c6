"""The table writer (localbalance.files.tables): one Markdown writer for the figures'
tables and the results doc."""

from localbalance.files.tables import Column, markdown_table, read_table, write_table


def test_a_cell_with_a_bar_stays_one_markdown_cell(tmp_path):
    """A value holding "|" is escaped in the .md table (write_table's and the results doc's,
    one writer), and read back whole from the CSV.
    Caught: write_table's own Markdown lines, which left the bar to split the cell."""
    rows = [{"note": "M | K", "x": 1.5}]
    columns = [Column("note", "note"), Column("x", "x", lambda v: f"{v:.1f}")]
    write_table(rows, columns, tmp_path / "t")
    md = (tmp_path / "t.md").read_text().splitlines()
    assert md == ["| note | x |", "|---|---|", "| M \\| K | 1.5 |"] == markdown_table(rows, columns)
    assert read_table(tmp_path / "t.csv") == rows
