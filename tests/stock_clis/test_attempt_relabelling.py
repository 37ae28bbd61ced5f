"""Attempt relabelling on real recorded play: windows start inside successful attempts and end at their goal."""

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import torch

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import get_task
from lerobot_play.policies.common.relabelling import redraw_starts


def _frames(root):
    files = sorted((root / "data").rglob("*.parquet"))
    table = pa.concat_tables([pq.read_table(f) for f in files])
    order = np.argsort(table.column("index").to_numpy())
    states = np.concatenate(
        [np.asarray(table.column(k).to_pylist(), dtype=np.float64) for k in (F.OBS_STATE, F.OBS_ENV_STATE)], 1
    )[order]
    behaviour = np.asarray(table.column(F.BEHAVIOUR_KEY).to_pylist(), dtype=object)[order]
    attempt = table.column(F.ATTEMPT_INDEX_KEY).to_numpy()[order]
    return states, behaviour, attempt


def test_gcbc_windows_reach_their_attempts_success_state(recorded_play):
    from lerobot.datasets import LeRobotDatasetMetadata
    from lerobot.policies.factory import make_policy, make_policy_config

    meta = LeRobotDatasetMetadata("local/recorded_play", root=recorded_play)
    cfg = make_policy_config(
        "gcbc", device="cpu", decoder_type="mlp", decoder_hidden_size=16, push_to_hub=False
    )
    policy = make_policy(cfg, ds_meta=meta)
    source = policy.window_source
    goal_rows = source.goal_rows
    assert goal_rows is not None and (goal_rows >= 0).any()
    states, behaviour, attempt = _frames(recorded_play)
    for row in torch.nonzero(goal_rows >= 0).squeeze(1).tolist()[::7]:
        goal = int(goal_rows[row])
        assert row <= goal and attempt[goal] == attempt[row]  # the goal lies in the frame's own attempt
        first = int(np.flatnonzero(attempt == attempt[row])[0])
        task = get_task(str(behaviour[row]))
        assert task.predicate(SceneState.from_vector(states[first]), SceneState.from_vector(states[goal]))
    # the sampler's frames outside attempts are redrawn inside them; the others are kept
    index = torch.arange(meta.total_frames)
    generator = torch.Generator().manual_seed(0)
    new, kept = redraw_starts(index, goal_rows, source._starts, source.table.first_index, generator)
    assert torch.equal(kept, goal_rows >= 0) and torch.equal(new[kept], index[kept])
    assert (goal_rows[new] >= 0).all()
    windows = source.windows({"index": index[:64], **source.table.frames(index[:64])}, generator)
    assert windows.is_pad.shape[0] == 64 and torch.isfinite(windows.goal).all()
