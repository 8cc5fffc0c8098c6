# The scenes: their files and their material-id maps on the budget's lattice (Fig. 1's
# top row), one job for every scene (each map takes well under a second).


wildcard_constraints:
    scene="|".join(SCENES),


MATERIAL_IDS = {s: f"{RESULTS}/scenes/{s}/material_ids.npy" for s in SCENES}


rule material_ids:
    input:
        scenes=[f"scenes/{s}/scene.xml" for s in SCENES],
        materials=MATERIALS,
        code=code("material_ids.py"),
    output:
        list(MATERIAL_IDS.values()),
    log:
        f"{LOGS}/scenes/material_ids.log",
    benchmark:
        benchmark("material_ids")
    conda:
        CONDA
    threads: 1
    params:
        resolution=BUDGET["resolution"],
        stride=BUDGET["stride"],
        variant=config["variant"],
    message:
        "Material-id maps of {SCENES} on the lattice of the film"
    script:
        "../scripts/material_ids.py"
