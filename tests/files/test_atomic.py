"""Files written whole or not at all (localbalance.files.atomic): a temporary file beside
the target, renamed over it on success, removed on failure, on real files of tmp_path."""

import os

import pytest

from localbalance.files.atomic import atomic_path, write_text


class Stop(Exception):
    """A failure of the writer inside atomic_path."""


def test_the_target_changes_only_once_the_write_is_done(tmp_path):
    """Inside atomic_path the target keeps its old content while the temporary file fills;
    on leaving, the target has the new content and the folder holds nothing else.
    Caught: atomic_path yielding the target itself (the old content gone while the new one
    was half-written)."""
    target = tmp_path / "table.csv"
    target.write_text("old\n")
    with atomic_path(target) as tmp:
        with open(tmp, "w") as f:
            f.write("new, half")
        assert target.read_text() == "old\n"
        with open(tmp, "a") as f:
            f.write(", whole\n")
        assert target.read_text() == "old\n"
    assert target.read_text() == "new, half, whole\n"
    assert os.listdir(tmp_path) == ["table.csv"]


def test_a_failed_write_leaves_the_old_file_and_no_partial(tmp_path):
    """A writer that raises inside atomic_path: the error comes through, the target is as
    before (its old content, or absent where there was none), and no temporary file stays.
    Caught: the finally's removal of the temporary file left out (.table.*.partial.csv
    stayed beside the target)."""
    target = tmp_path / "table.csv"
    target.write_text("old\n")
    with pytest.raises(Stop):
        with atomic_path(target) as tmp:
            with open(tmp, "w") as f:
                f.write("new, half")
            raise Stop
    assert target.read_text() == "old\n"
    assert os.listdir(tmp_path) == ["table.csv"]
    absent = tmp_path / "absent.txt"
    with pytest.raises(Stop):
        with atomic_path(absent):
            raise Stop
    assert os.listdir(tmp_path) == ["table.csv"]


def test_the_temporary_file_is_hidden_beside_the_target_with_its_extension(tmp_path):
    """The temporary path is in the target's own folder (so that the rename is one of a
    filesystem), hidden, marked partial, and ends in the target's extension (writers that
    pick a format by the name, EXR or PNG, see the right one); a missing folder is made.
    Caught: mkstemp's suffix without the extension (the temporary name ended ".partial",
    its format lost); and the os.makedirs left out (mkstemp found no folder a/b)."""
    target = tmp_path / "a" / "b" / "image.exr"
    with atomic_path(target) as tmp:
        assert os.path.dirname(tmp) == str(target.parent)
        name = os.path.basename(tmp)
        assert name.startswith(".image.") and name.endswith(".partial.exr"), name
        assert os.path.exists(tmp)
    assert target.exists() and os.listdir(target.parent) == ["image.exr"]


def test_write_text_writes_utf8_whole_over_an_old_file(tmp_path):
    """write_text: the text in UTF-8 (the claims' units and Greek letters), over an old
    file, and through a relative path (the folder of the working directory).
    Caught: atomic_path's folder as os.path.dirname(path), without abspath (for a bare
    file name, os.makedirs('') raised FileNotFoundError)."""
    target = tmp_path / "notes.md"
    target.write_text("old text that is longer than the new one\n")
    text = "α = 0.300 ± 0.012, 12.3 ± 0.6 %, × 1.5 – ok\n"
    write_text(target, text)
    assert target.read_bytes() == text.encode("utf-8")
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        write_text("relative.txt", "here\n")
    finally:
        os.chdir(cwd)
    assert (tmp_path / "relative.txt").read_text() == "here\n"
    assert sorted(os.listdir(tmp_path)) == ["notes.md", "relative.txt"]
