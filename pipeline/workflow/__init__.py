"""The top floor: what the Snakefile and ``bin/run`` call before any job (the pre-check of
every input). It may import every floor below it; nothing imports it back."""
