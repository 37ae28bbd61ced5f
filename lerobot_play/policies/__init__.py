"""Policies registered with LeRobot (configs only are imported here; modeling modules load lazily)."""
