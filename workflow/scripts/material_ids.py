"""Material-id map of a scene (indices into localbalance.materials.MATERIAL_IDS)."""

import sys

import numpy as np

from localbalance.atomic import atomic_path
from localbalance.backend import set_variant

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

set_variant(snakemake.params.variant, snakemake.threads)
import mitsuba as mi  # noqa: E402  (after set_variant)

from localbalance.matid import material_id_map  # noqa: E402

resolution = str(snakemake.params.resolution)
width, _, height = resolution.partition("x")
size = {"resx": int(width)} | ({"resy": int(height)} if height else {})
ids = material_id_map(mi.load_file(snakemake.input.scene, **size))
with atomic_path(snakemake.output[0]) as tmp:
    np.save(tmp, ids)
