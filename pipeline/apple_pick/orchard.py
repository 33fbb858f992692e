"""Orchard task model of Guo et al. 2023 (the shared canopy-face generator of
:mod:`pipeline.toolkit.orchard`), under the study's own name."""
from pipeline.toolkit.orchard import (INTO_CANOPY, Apple, Canopy, Orchard, apples_from_config,  # noqa: F401
                                      approach_directions, back_off, orchard_from_config, pick_pose,
                                      pre_pick_pose, safe_poses, sample_apples, sample_canopy)
