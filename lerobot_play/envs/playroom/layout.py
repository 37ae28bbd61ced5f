"""Named geometry of the Playroom scene (metres, radians), shared by the predicates and the start samplers.

These numbers describe ``assets/*.xml``; ``tests/envs/test_assets.py`` checks them against the compiled
model, so the MJCF and this module cannot drift apart silently. They are plain constants (no MJCF names):
the predicates read them to decide "in the drawer", "on the shelf", "flat", ... from the 19-D state alone.
"""

from __future__ import annotations

import numpy as np

from lerobot_play.datasets.features import DESK_HEIGHT

# --- control timing -------------------------------------------------------------------------------------
PHYSICS_TIMESTEP = 1.0 / 480.0
"""MuJoCo timestep (s)."""
N_SUBSTEPS = 16
"""Physics steps per 30 Hz control step (16 x 1/480 s = 1/30 s)."""

# --- desk ----------------------------------------------------------------------------------------------
DESK_X = (-0.25, 0.85)
"""Extent of the desk top along x (m)."""
DESK_Y = (-0.36, 0.55)
"""Extent of the desk top along y (m); the drawer slides out past the right edge (y = -0.36)."""

# --- block ---------------------------------------------------------------------------------------------
BLOCK_HALF_SIZE = (0.05, 0.025, 0.025)
"""Half extents of the block along its own x (long axis), y and z (m)."""
BLOCK_MASS = 0.15
"""Block mass (kg)."""
BLOCK_FLAT_Z = DESK_HEIGHT + BLOCK_HALF_SIZE[2]
"""Height of the block centre when it lies flat on the desk (m)."""
BLOCK_UPRIGHT_Z = DESK_HEIGHT + BLOCK_HALF_SIZE[0]
"""Height of the block centre when it stands upright on the desk (m)."""
BLOCK_PLAY_X = (0.30, 0.44)
"""Region of the desk where play resets put the block, x (m): in front of the cabinet and buttons. Nearer
the base than ~0.30 m the arm cannot keep the hand level below z ~0.1 m (knock and sweep misses)."""
BLOCK_PLAY_Y = (-0.24, 0.24)
"""Region of the desk where play resets put the block, y (m)."""

# --- drawer (slides along -y) --------------------------------------------------------------------------
DRAWER_TRAVEL = 0.15
"""Drawer joint range (m): 0 = closed, 0.15 = fully open."""
DRAWER_INNER_X = (0.18, 0.38)
"""Inside of the drawer tray along x (m)."""
DRAWER_INNER_Y_CLOSED = (-0.362, -0.202)
"""Inside of the drawer tray along y when closed (m); it shifts by -drawer when open."""
DRAWER_FLOOR_Z = -0.115
"""Top of the drawer floor (m)."""
DRAWER_HANDLE_X = 0.28
"""Handle centre along x (m); the hook gap is between the bar and the front panel."""
DRAWER_HOOK_Y_CLOSED = -0.394
"""y of the middle of the gap between handle bar and front panel when the drawer is closed (m)."""
DRAWER_HANDLE_Z = -0.02
"""Height of the handle bar centre (m)."""

# --- cabinet, shelf, sliding door (slides along -y) -------------------------------------------------------
CABINET_TOP_Z = 0.15
"""Top of the cabinet = the shelf floor (m)."""
SHELF_INNER_X = (0.56, 0.73)
"""Inside of the shelf cubby along x (m); open towards the robot."""
SHELF_INNER_Y = (0.005, 0.295)
"""Inside of the shelf cubby along y (m)."""
DOOR_TRAVEL = 0.28
"""Sliding-door joint range (m): 0 = fully left (closed), 0.28 = fully right (open)."""
DOOR_HANDLE_X = 0.485
"""Door handle bar centre along x (m)."""
DOOR_HANDLE_Y_CLOSED = 0.15
"""Door handle centre along y with the door fully left (m); it moves by -door."""
DOOR_HANDLE_Z = (0.065, 0.165)
"""Vertical extent of the door handle bar (m)."""

# --- buttons and lights ---------------------------------------------------------------------------------
BUTTON_NAMES = ("red", "green", "blue")
"""The three buttons (and their lights), in observation order."""
BUTTON_XY = ((0.30, 0.36), (0.40, 0.36), (0.50, 0.36))
"""Button centres on the desk (m)."""
BUTTON_TOP_Z = 0.045
"""Height of a button cap top at rest (m)."""
BUTTON_TRAVEL = 0.015
"""Button joint range (m): 0 = up (rest), 0.015 = bottomed out."""
BUTTON_PRESS_DEPTH = 0.008
"""Displacement past which a press is counted and its light toggles (m)."""
BUTTON_RELEASE_DEPTH = 0.004
"""Displacement below which a button counts as released again (hysteresis) (m)."""

# --- gripper -------------------------------------------------------------------------------------------
FINGER_RANGE = (0.0, 0.04)
"""Opening of each finger from the gripper centre line (m)."""
FINGERTIP_BELOW_EE = 0.015
"""The finger pads' tips reach this far below the end-effector point ``gripper/ee`` (m; the hand pointing
down)."""

# --- arm -----------------------------------------------------------------------------------------------
HOME_ARM_QPOS = np.array([0.0, -0.4141, 0.0, -2.5842, 0.0, 2.1701, 0.0])
"""Arm joints of the ``home`` keyframe (rad): gripper pointing down at ``HOME_EE_POS``."""
HOME_EE_POS = np.array([0.40, 0.0, 0.25])
"""End-effector position at home (m)."""
HOME_EE_ROT = np.diag([1.0, -1.0, -1.0])
"""End-effector rotation matrix at home (world from EE): pointing down, fingers closing along world y."""

WORKSPACE_LOW = np.array([0.10, -0.62, -0.095])
"""Lower corner of the box the end-effector target is clipped to (m)."""
WORKSPACE_HIGH = np.array([0.80, 0.50, 0.50])
"""Upper corner of the box the end-effector target is clipped to (m)."""

# --- scene bounds for the stability check -----------------------------------------------------------------
SCENE_LOW = np.array([-0.30, -0.75, -0.20])
"""Lower corner of the box the block must stay in (m); below the desk only the drawer is allowed."""
SCENE_HIGH = np.array([0.90, 0.60, 1.00])
"""Upper corner of the box the block must stay in (m)."""
