"""Symbolic layer of the pipeline: arm files, DH transforms, FK/Jacobian CasADi Functions."""
from .arm import Arm, ArmFileError, DesignVariable, Joint
from .arm_files import available_arms, load_arm, parse_arm
from .kinematics import Kinematics, build_kinematics, kinematics

__all__ = [
    "Arm", "ArmFileError", "DesignVariable", "Joint", "Kinematics", "available_arms",
    "build_kinematics", "kinematics", "load_arm", "parse_arm",
]
