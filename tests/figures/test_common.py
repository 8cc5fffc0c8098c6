"""What the kinds' drawings share (localbalance.figures.common): what an image says of the
lattice it shows and of the numbers beside it."""

from types import SimpleNamespace

import pytest

from localbalance.figures import common
from localbalance.vocabulary import Row, Stat


def _picture(film, stride):
    return SimpleNamespace(stats={Stat.FILM_RESOLUTION: film, Stat.STRIDE: stride, Stat.SEED: 1, Stat.N: 64})


def test_the_sources_name_the_pictures_lattice_and_the_numbers():
    """The pictures' lattice is the render's, the numbers' that of the row's stride over
    the same film; numbers of another film than the pictures' are an error, never drawn
    side by side. Caught: the film check left out of sources (a 32² picture captioned with
    a 16² film's numbers)."""
    row = {Row.FILM: 512, Row.STRIDE: 4, Row.SEEDS: 3, Row.N: 256}
    assert common.lattice(_picture((512, 512), 16)) == "a 32² lattice of a 512² film"
    assert common.lattice(_picture((640, 480), 1)) == "the whole 640×480 film"
    assert common.sources(_picture((512, 512), 16), row) == (
        "pictures: a 32² lattice of a 512² film, seed 1, N = 64; "
        "numbers: a 128² lattice of a 512² film, N = 256, mean over 3 seeds")
    with pytest.raises(ValueError, match=r"the pictures' film \(16, 16\) is not the numbers' \(512\)"):
        common.sources(_picture((16, 16), 1), row)
