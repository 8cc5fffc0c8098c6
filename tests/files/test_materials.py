"""Table 1 of the supplemental (src/localbalance/data/materials.yaml, package data); bsdf_dict maps it to Mitsuba."""

import numpy as np
import pytest

from localbalance.files.materials import MATERIAL_IDS, bsdf_dict, load_materials
from localbalance.files.matid import TABLE_COLOURS, colour_id_map

AL = ((1.5580, 1.0152, 0.63324), (7.7124, 6.6273, 5.4544))
# Table 1, typed from the supplemental (the test's independent copy of the numbers).
LAMBERT = {"1": (0.68, 0.71, 0.725), "2": (0.63, 0.065, 0.05), "3": (0.14, 0.45, 0.091),
           "6": (0.8, 0.8, 0.8), "9": (0.481, 0.457, 0.8)}
GGX = {  # id: (roughness, eta, k, name)
    "4.a": (0.1, *AL, "aluminium"), "4.b": (0.001, *AL, "aluminium"), "4.c": (0.2, *AL, "aluminium"),
    "5": (0.2, (0.27527, 0.91110, 1.2404), (3.3726, 2.6202, 2.3929), "copper"),
    "7": (0.05, (0.11114, 0.29172, 1.4733), (1.7702, 2.3914, 3.5041), "gold"),
    "8": (0.1, (3.1170, 2.9936, 2.8555), (2.7282, 2.5065, 2.4078), "titanium carbide"),
    "10": (0.9, (3.6777, 3.3376, 2.5480), (7.1884, 4.0247, 1.3820), "custom"),
    "11": (0.65, (3.0272, 2.0552, 1.5506), (2.6332, 0.62672, 0.17958), "custom"),
}


def test_table_has_13_entries_in_table_order():
    table = load_materials()
    assert tuple(table) == MATERIAL_IDS == ("1", "2", "3", "4.a", "4.b", "4.c", "5", "6", "7", "8", "9", "10", "11")


@pytest.mark.parametrize("mid", sorted(LAMBERT))
def test_lambert_values(mid):
    entry = load_materials()[mid]
    assert entry["type"] == "lambert" and tuple(entry["albedo"]) == LAMBERT[mid]


@pytest.mark.parametrize("mid", sorted(GGX))
def test_ggx_values(mid):
    entry = load_materials()[mid]
    roughness, eta, k, name = GGX[mid]
    assert entry["type"] == "ggx" and entry["name"] == name
    assert (entry["roughness"], tuple(entry["eta"]), tuple(entry["k"])) == (roughness, eta, k)


def test_bsdf_dicts():
    table = load_materials()
    assert bsdf_dict(table["2"]) == {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.63, 0.065, 0.05]}}
    assert bsdf_dict(table["7"]) == {
        "type": "roughconductor", "distribution": "ggx", "alpha": 0.05,
        "eta": {"type": "rgb", "value": [0.11114, 0.29172, 1.4733]},
        "k": {"type": "rgb", "value": [1.7702, 2.3914, 3.5041]}}


def test_malformed_table_is_rejected(tmp_path):
    bad = tmp_path / "materials.yaml"
    bad.write_text('materials:\n  - {id: "1", type: ggx, roughness: 0.1}\n')
    with pytest.raises(ValueError, match="missing"):
        load_materials(bad)
    bad.write_text('materials:\n  - {id: "1", type: lambert, albedo: [1, 1, 1]}\n')
    with pytest.raises(ValueError, match="differ from Table 1"):
        load_materials(bad)


def test_any_number_of_materials_has_distinct_colours():
    """The id image's colours: Table 1's chosen ones, then generated ones for further ids
    (a 14th material and beyond), all distinct, the background black.

    Caught: the former 13-row table (a 14th material's id raised IndexError)."""
    ids = np.arange(-1, 40).reshape(1, -1)
    image = colour_id_map(ids)
    assert image.shape == (1, 41, 3) and np.all(image[0, 0] == 0)
    np.testing.assert_array_equal(image[0, 1:1 + len(MATERIAL_IDS)], TABLE_COLOURS)
    colours = image[0, 1:]
    distance = np.linalg.norm(colours[:, None] - colours[None, :], axis=-1) + np.eye(len(colours))
    assert distance.min() > 0.02 and np.all((colours >= 0) & (colours <= 1))
