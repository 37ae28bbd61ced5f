"""Simulated robots for ``lerobot-record``."""
