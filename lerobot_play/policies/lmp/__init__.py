"""LMP (policy type ``lmp``): config here; the model loads lazily from ``modeling_lmp``."""

from lerobot_play.policies.lmp.configuration_lmp import LMPConfig

__all__ = ["LMPConfig"]
