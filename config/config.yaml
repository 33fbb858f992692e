# Default configuration: paper scale ("full"). Override with
#   snakemake --configfile config/smoke.yaml
# Every random draw in the pipeline is spawned from `seed`.
run_name: full
seed: 7

# Arm files (casadi_models/arms/<name>.yaml) the workflow builds and checks.
arms: [tomato7, prrpr, apple6, prubot7, prubot_arm4]

fk_check:
  n_random: 200          # random joint vectors per arm compared against the numpy DH product
  tolerance_m: 1.0e-9    # largest allowed difference of any pose entry [m or 1]
