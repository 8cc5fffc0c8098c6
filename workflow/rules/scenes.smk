# The scenes: their files and their material-id maps on the budget's lattice (the claims'
# masks) and on its display lattice (the scenes figure's top row), one job for every scene
# (each map takes well under a second).


wildcard_constraints:
    scene="|".join(SCENES),


# The paths of the material-id maps (Table 1's ids are localbalance.files.materials.MATERIAL_IDS)
ID_MAPS = {s: f"{RESULTS}/scenes/{s}/material_ids.npy" for s in SCENES}
# the scenes figure's: the display lattice's, or the budget's where it has none
DISPLAY_ID_MAPS = (
    {s: f"{RESULTS}/scenes/{s}/display/material_ids.npy" for s in SCENES}
    if PLAN.display
    else {}
)
PICTURE_ID_MAPS = DISPLAY_ID_MAPS or ID_MAPS


rule material_ids:
    input:
        scenes=[f"scenes/{s}/scene.xml" for s in SCENES],
        materials=MATERIALS,
        code=code("material_ids.py"),
    output:
        ids=list(ID_MAPS.values()),
        display=list(DISPLAY_ID_MAPS.values()),
    log:
        f"{LOGS}/scenes/material_ids.log",
    benchmark:
        benchmark("material_ids")
    conda:
        CONDA
    threads: 1
    params:
        resolution=BUDGET.resolution,
        strides={
            "ids": BUDGET.stride,
            "display": PLAN.display and PLAN.display.stride,
        },
        variant=SETTINGS.variant,
    message:
        "Material-id maps of {SCENES} on the lattices of the film"
    script:
        "../scripts/material_ids.py"
