"""Play-BC (policy type ``play_bc``): config here; the model loads lazily from ``modeling_play_bc``."""

from lerobot_play.policies.play_bc.configuration_play_bc import PlayBCConfig

__all__ = ["PlayBCConfig"]
