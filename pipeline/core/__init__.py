"""Floor 1b of the pipeline: what every study and the run driver share."""
