"""Material-id map of a scene (indices into localbalance.files.materials.MATERIAL_IDS)."""

import sys

import numpy as np

from localbalance.files.atomic import atomic_path
from localbalance.backend import set_variant

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

# Dr.Jit's default thread pool: with 1 thread, loading the statue's sky.exr deadlocks.
set_variant(snakemake.params.variant)
from localbalance.files.scenes import load_scene, parse_resolution  # noqa: E402  (after set_variant)
from localbalance.files.matid import material_id_map  # noqa: E402

size = parse_resolution(snakemake.params.resolution)  # the renders' own reading of R | WxH
ids = material_id_map(load_scene(snakemake.input.scene, size))
with atomic_path(snakemake.output[0]) as tmp:
    np.save(tmp, ids)
