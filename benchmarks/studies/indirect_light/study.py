"""Study: is the rebuilt indirect Cornell box lit mostly directly because of where its
reversed light hangs?

The supplemental says only that the ceiling light's direction is reversed (Section 1,
scene 3). Ours hangs at y = 0.75 (scenes/cornell-indirect/README.md says why); the
original box's light is at y = 0.98, just under the ceiling. One change: the light's
height, everything else as built. For each height, the ground truths of the default
budget's lattice (Mitsuba's `path`, direct: max_depth 2, global: the budget's max_depth)
give the share of the light that arrives directly over the lit Table 1 surfaces, as the
claims measure it (claims/quantities.py), with its standard error. Its table goes into the
package's data/studies/indirect_light/, which the claims read for the scene's rows.

    .venv/bin/python benchmarks/studies/indirect_light/study.py [--spp 32768]

Answer: the claims table's note on "cornell-indirect: indirect illumination dominates".
"""

import argparse
import datetime
import json
import re
import sys
import tempfile
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import common  # noqa: E402

SCENE = "cornell-indirect"
OUT = ROOT / "src" / "localbalance" / "data" / "studies" / HERE.name
BUILT, ORIGINAL = 0.75, 0.98   # the light's height as built, and the original box's
LIGHT = re.compile(r'(<shape type="rectangle" id="light">\s*<transform name="to_world">\s*<matrix value="'
                   r'(?:\S+ ){7})(\S+)')


def at_height(text: str, y: float) -> str:
    """The scene XML with its light's translation along y set to ``y``."""
    found = LIGHT.search(text)
    if found is None or float(found.group(2)) != BUILT:
        raise ValueError(f"{SCENE}: no light at y = {BUILT} where the study expects it")
    return text[:found.start(2)] + f"{y:g}" + text[found.end(2):]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--spp", type=int, default=None, help="ground-truth samples (default: the default budget's)")
    args = parser.parse_args()
    config = yaml.safe_load(common.CONFIG.read_text())
    budget = config["budgets"]["default"]
    spp = args.spp or budget["groundtruth_spp"]

    from localbalance.backend import set_variant
    set_variant("llvm_ad_rgb")
    import numpy as np

    from localbalance.files import outputs
    from localbalance.files.matid import material_id_map
    from localbalance.files.scenes import load_scene, parse_resolution
    from localbalance.host import machine
    from localbalance.claims.quantities import QUANTITIES_STEM, direct_share, masks, pixel_share
    from localbalance.claims.report import QUANTITY_COLUMNS
    from localbalance.claims.results_doc import commit
    from localbalance.method import run
    from localbalance.files.tables import write_table

    size, stride = parse_resolution(budget["resolution"]), budget["stride"]
    text = Path(common.scene_path(SCENE)).read_text()
    rows, record = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for y in (BUILT, ORIGINAL):
            path = Path(common.scene_path(SCENE)).with_name(f".study-light-{y:g}.xml")
            path.write_text(at_height(text, y))
            try:
                scene = load_scene(str(path), size)
            finally:
                path.unlink()
            ids = material_id_map(scene)[stride // 2::stride, stride // 2::stride]
            folders = {}
            for name, depth in (("direct", 2), ("global", budget["max_depth"])):
                folder = f"{tmp}/{y:g}/{name}"
                outputs.write([run.groundtruth(scene, spp, depth, seed=budget["seeds"]["groundtruth"],
                                               stride=stride, progress=False)], [folder])
                folders[name] = outputs.RenderFolder(folder)
            m = masks(folders["direct"], folders["global"], np.asarray(ids))
            share, se = direct_share(folders["direct"], folders["global"], m["lit"])
            pixels, pixels_se = pixel_share(m["direct"], m["lit"])
            label = "as built" if y == BUILT else "the original box's height"
            rows.append({"scene": SCENE if y == ORIGINAL else f"{SCENE} (as built)", "name": "groundtruth",
                         "direct_light_share": share, "direct_light_share_se": se,
                         "direct_pixel_share": pixels, "direct_pixel_share_se": pixels_se,
                         **{f"pixels_{k}": int(v.sum()) for k, v in m.items()}})
            record.append({"light_y": y, "what": label, "direct_light_share": share, "se": se})
            print(f"light at y = {y:g} ({label}): direct share of the light {100 * share:.1f} ± {100 * se:.1f} %")
    OUT.mkdir(parents=True, exist_ok=True)
    write_table(rows, QUANTITY_COLUMNS, OUT / QUANTITIES_STEM,
                f"{SCENE}'s ground truths with the light at y = {ORIGINAL:g} (the row named {SCENE}) and as "
                f"built (y = {BUILT:g}); benchmarks/studies/{HERE.name}/study.py")
    (OUT / "run.json").write_text(json.dumps({
        "commit": commit(ROOT), "machine": machine(),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "command": f"benchmarks/studies/{HERE.name}/study.py --spp {spp}",
        "lattice": f"{size[0]}x{size[1]} film, stride {stride}", "heights": record}, indent=2) + "\n")


if __name__ == "__main__":
    main()
