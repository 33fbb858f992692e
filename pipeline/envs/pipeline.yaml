# Software of every rule. The README's commands install the same pins into .venv
# with pip (pyproject.toml); this file lets `snakemake --use-conda` do the same.
channels: [conda-forge]
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
