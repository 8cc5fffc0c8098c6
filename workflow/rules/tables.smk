# Tables: Table 1 (the materials) and the `tables` target (Table 1, every figure's
# data table and the validation of every render against the ground truth).


localrules:
    tables,
    table01,


rule tables:
    input:
        table_files(),


rule table01:
    input:
        materials=MATERIALS,
        code=code("table_materials.py"),
    output:
        csv=report(
            f"{FIGURES}/table01_materials.csv",
            category="Tables",
            caption="../report/table01.rst",
        ),
        md=f"{FIGURES}/table01_materials.md",
        tex=f"{FIGURES}/table01_materials.tex",
    log:
        f"{LOGS}/tables/table01_materials.log",
    benchmark:
        benchmark("table01")
    conda:
        CONDA
    message:
        "Table 1: the materials of the package's data/materials.yaml"
    script:
        "../scripts/table_materials.py"
