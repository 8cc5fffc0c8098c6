# The scenes: their files and their material-id maps (Fig. 1's top row).


wildcard_constraints:
    scene="|".join(SCENES),


rule material_ids:
    input:
        scene="scenes/{scene}/scene.xml",
        materials="config/materials.yaml",
    output:
        f"{RESULTS}/scenes/{{scene}}/material_ids.npy",
    log:
        f"{LOGS}/scenes/{{scene}}/material_ids.log",
    conda:
        "../../environment.yml"
    threads: 1
    params:
        resolution=PROF["resolution"],
        variant=config["variant"],
    message:
        "Material-id map of {wildcards.scene}"
    script:
        "../scripts/material_ids.py"
