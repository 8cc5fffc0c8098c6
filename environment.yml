# The same environment as pyproject.toml, for conda users:
#   conda env create -f environment.yml && conda activate localbalance
name: localbalance
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy>=1.26
  - matplotlib>=3.8
  - pyyaml>=6
  - colour-science>=0.4.4
  - openexr-python>=3,<4
  - snakemake>=9,<10
  - snakemake-executor-plugin-slurm>=2,<3
  - pytest>=8
  - snakefmt
  - pip:
      - mitsuba==3.9.1
      - drjit==1.5.0
      - karellen-llvm-core==23.1.4.post8
      - -e .
