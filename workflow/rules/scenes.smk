# The scenes: their files and their material-id maps (Fig. 1's top row).


wildcard_constraints:
    scene="|".join(SCENES),


rule material_ids:
    input:
        scene="scenes/{scene}/scene.xml",
        materials=MATERIALS,
        code=code("material_ids.py"),
    output:
        f"{RESULTS}/scenes/{{scene}}/material_ids.npy",
    log:
        f"{LOGS}/scenes/{{scene}}/material_ids.log",
    conda:
        CONDA
    threads: 1
    params:
        resolution=BUDGET["resolution"],
        variant=config["variant"],
    message:
        "Material-id map of {wildcards.scene}"
    script:
        "../scripts/material_ids.py"
