"""`lerobot-play make-suite` regenerates the shipped instances (to float rounding); `tour` writes its files."""

from __future__ import annotations

import json

import numpy as np

from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.scripts import make_suite, tour

TASKS = ("push_red", "open_drawer", "grasp_flat")


def test_make_suite_regenerates_the_shipped_instances(tmp_path):
    out = tmp_path / "suite_v1.npz"
    make_suite.main([f"--output={out}", "--n_per_task=2", f"--tasks={','.join(TASKS)}"])
    manifest = json.loads(out.with_suffix(".json").read_text())
    assert manifest["predicate_version"] == load_suite()["push_red"][0].predicate_version
    regenerated = load_suite(directory=tmp_path)
    shipped = load_suite()
    assert set(regenerated) == set(TASKS)
    for task in TASKS:
        assert len(regenerated[task]) == 2
        for new, old in zip(regenerated[task], shipped[task][:2], strict=True):
            assert new.meta["seed"] == old.meta["seed"]
            # Same seeds, same solver rollouts; floats agree to rounding across CPU types (MuJoCo and
            # numpy take different SIMD paths on AVX2 and AVX-512 machines: ~1e-13) and MuJoCo versions
            # (the suite was made with 4.0.1; the pinned 4.1.0 moves settled goals by up to 9.5e-9).
            np.testing.assert_allclose(new.physics_state, old.physics_state, rtol=0, atol=1e-7)
            np.testing.assert_allclose(new.goal, old.goal, rtol=0, atol=1e-7)


def test_tour_writes_videos_and_contact_sheet(tmp_path, capsys):
    tour.main([f"--output_dir={tmp_path}", "--tasks=push_blue", "--size=64"])
    assert (tmp_path / "push_blue.mp4").stat().st_size > 0 or (tmp_path / "push_blue.gif").stat().st_size > 0
    assert (tmp_path / "contact_sheet.png").stat().st_size > 0
    assert "push_blue" in capsys.readouterr().out
