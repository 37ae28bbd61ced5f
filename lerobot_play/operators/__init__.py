"""Scripted play operators: the stochastic "human" that produces play data through the action interface."""
