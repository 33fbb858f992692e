"""Floor 1b of the pipeline, shared by everything above it: configuration and its checks,
the strict YAML loader, JSON files (:mod:`pipeline.core.io`), logs, code provenance,
resume after an interruption, the ``summary.json`` contract and plotting."""
