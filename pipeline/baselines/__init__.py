"""Study baselines: commercial arms (UR5e, KUKA LBR iiwa 14, Franka Panda) on the papers' task sets."""
