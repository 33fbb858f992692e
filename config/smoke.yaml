# Tiny configuration for CI: the whole DAG, small sizes. Merged over config.yaml.
run_name: smoke
fk_check:
  n_random: 20
