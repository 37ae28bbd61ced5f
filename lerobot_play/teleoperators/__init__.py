"""Teleoperators (scripted play operator, keyboard) for ``lerobot-record``."""
