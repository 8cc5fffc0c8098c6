# Software of every rule, for `snakemake --software-deployment-method conda`; the
# same pins as pyproject.toml. The localbalance package itself is this checkout's
# src/ (run with PYTHONPATH=src, or `pip install -e .` into the environment).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - mitsuba==3.9.1
      - drjit==1.5.0
      - karellen-llvm-core==23.1.4.post8
      - matplotlib>=3.8
      - OpenEXR>=3,<4
      - colour-science>=0.4.4
      - numpy>=1.26
      - pyyaml>=6
      - pillow
