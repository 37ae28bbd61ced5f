"""The scene's contact exclusions are exact: an excluded body pair can never touch, so excluding it
cannot change a trajectory (it only saves collision tests)."""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pytest

from lerobot_play.envs.playroom.physics import SCENE_XML

STEP = 0.0005
"""Grid step of the joint sweeps (m)."""
BEYOND = 0.05
"""How far past each end of the joint range the sweep goes (m); joint limits are soft (a few mm)."""
CLEARANCE = 0.002
"""Smallest distance required between the pair's geoms anywhere on the sweep (m)."""
EXACT_EXCLUSIONS = {"door": "door/joint"}
"""Excluded (world, body) pairs proven here, with the slide joint that moves the body."""


def _model(keep_excludes: bool) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_file(str(SCENE_XML))
    if not keep_excludes:
        for exclude in list(spec.excludes):
            if exclude.bodyname2 in EXACT_EXCLUSIONS or exclude.bodyname1 in EXACT_EXCLUSIONS:
                spec.delete(exclude)
    return spec.compile()


def test_shipped_model_excludes_the_pairs():
    m = _model(keep_excludes=True)
    signatures = {int(s) for s in m.exclude_signature}
    for body in EXACT_EXCLUSIONS:
        assert (0 << 16) + m.body(body).id in signatures, body


@pytest.mark.parametrize("body", sorted(EXACT_EXCLUSIONS))
def test_excluded_body_never_comes_near_the_world(body):
    m = _model(keep_excludes=False)
    d = mujoco.MjData(m)
    joint = m.joint(EXACT_EXCLUSIONS[body])
    assert joint.type[0] == mujoco.mjtJoint.mjJNT_SLIDE and m.body_jntnum[m.body(body).id] == 1
    bid = m.body(body).id
    geoms = [
        g for g in range(m.ngeom) if m.geom_bodyid[g] == bid and m.geom_contype[g] | m.geom_conaffinity[g]
    ]
    world = [g for g in range(m.ngeom) if m.geom_bodyid[g] == 0 and m.geom_contype[g] | m.geom_conaffinity[g]]
    assert geoms and world and all(m.geom_margin[g] == 0.0 for g in geoms + world)
    lo, hi = m.jnt_range[joint.id]
    closest = np.inf
    for q in np.arange(lo - BEYOND, hi + BEYOND + STEP / 2, STEP):
        mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
        d.qpos[joint.qposadr[0]] = q
        mujoco.mj_forward(m, d)  # runs mj_collision
        pairs = {(int(c.geom1), int(c.geom2)) for c in d.contact[: d.ncon]}
        assert not any(a in geoms and b in world or b in geoms and a in world for a, b in pairs), q
        for g1 in geoms:
            for g2 in world:
                closest = min(closest, mujoco.mj_geomDistance(m, d, g1, g2, 1.0, None))
    # a slide joint moves the geoms rigidly, so distances change at most 1:1 with q: between grid points
    # the pair stays at least closest - STEP / 2 apart
    assert closest - STEP / 2 > CLEARANCE, f"{body}: closest approach {closest:.4f} m"


def test_the_scene_xml_names_only_known_exclusions():
    # any new <exclude> of a world pair needs a sweep here (buttons: the caps slide inside their housings)
    text = "".join(p.read_text() for p in SCENE_XML.parent.glob("*.xml"))
    excluded = set(re.findall(r'<exclude body1="world" body2="([^"]+)"', text))
    assert excluded == set(EXACT_EXCLUSIONS) | {"buttons/red", "buttons/green", "buttons/blue"}
