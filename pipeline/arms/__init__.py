"""Checks of the arm files: the CasADi FK against an independent DH product
(:mod:`~pipeline.arms.fk_check`, :mod:`~pipeline.arms.dh_reference`) and the URDF export
read back by other parsers (:mod:`~pipeline.arms.urdf_check`)."""
