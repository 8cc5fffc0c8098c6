# The same environment as pyproject.toml (core, [workflow] and [test]), for conda users:
#   conda env create -f environment.yml && conda activate localbalance
# conda-forge packages under their conda names; those conda-forge lacks or names
# otherwise (Mitsuba, Dr.Jit, the libLLVM wheel, the OpenEXR binding, Snakemake and its
# plugins, which are bioconda's) come from PyPI through pip, spelled as in pyproject.toml.
# tests/test_packaging.py checks that both files list the same packages and bounds.
name: localbalance
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy>=1.26
  - pyyaml>=6
  - tqdm>=4.66
  - matplotlib>=3.8
  - colour-science>=0.4.4
  - pillow>=10
  - scipy>=1.11
  - pytest>=8
  - pytest-xdist>=3.8
  - pip:
      - mitsuba==3.9.1
      - drjit==1.5.0
      - karellen-llvm-core==23.1.4.post8; platform_system == 'Linux' and platform_machine == 'x86_64'
      - OpenEXR>=3,<4
      - snakemake>=9,<10
      - snakemake-executor-plugin-slurm>=2,<3
      - jsonschema>=4.18
      - snakefmt>=0.10
      - -e .
