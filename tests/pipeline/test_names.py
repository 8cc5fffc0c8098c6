"""The render names' grammar (localbalance.pipeline.names): every name round-trips, a bad
one names the grammar."""

import pytest

from localbalance.pipeline.names import parse, series_out


@pytest.mark.parametrize("name", ["s2-none", "s3-none", "s2-global-M32-K8", "s2-direct-M128-K16",
                                  "s2-global-M8-K2-a0.1", "s3-global-M512-K1", "s2-global-M32",
                                  "s2-global-M32-K8-grid", "s2-global-M32-K8-grid-reuse-pooled",
                                  "s2-global-M32-a0.1-newton-pooled-efficiency", "s3-direct-M8-K1-efficiency",
                                  "s2-none-N4096", "s2-none-N4096-f64", "s2-none-f64",
                                  "s3-global-M128-K8-grid-N4096", "s2-direct-M128-K8-N4096-f256"])
def test_names_round_trip(name):
    assert str(parse(name)) == name


@pytest.mark.parametrize("name", ["s4-none", "s2-none-K1", "s2-global", "s2-global-K8", "x", "s2-none-M8",
                                  "s2-none-grid", "s2-global-M8-K2-newton", "s2-global-M8-K2-foo",
                                  "s2-global-M8-K2-efficiency-grid", "s2-global-M8-K2-variance",
                                  "s2-global-M8-K2-f64-N4096", "s2-none-K1-N64", "s2-none-f"])
def test_bad_names_name_the_grammar(name):
    with pytest.raises(ValueError, match="does not match"):
        parse(name)


def test_series_out_puts_each_k_of_a_learning_run_in_its_folder():
    assert series_out("R/s2-none-N48", "s2-none-N48") == "R/s2-none-N48"
    assert series_out("R/s2-global-M8", "s2-global-M8") == "R/s2-global-M8/K{K}"
