"""Environments: the Playroom (MuJoCo), registered with gymnasium and as LeRobot env type ``playroom``."""
