"""GCBC (policy type ``gcbc``): config here; the model loads lazily from ``modeling_gcbc``."""

from lerobot_play.policies.gcbc.configuration_gcbc import GCBCConfig

__all__ = ["GCBCConfig"]
