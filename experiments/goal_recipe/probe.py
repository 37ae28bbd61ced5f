"""actions fast probe of the goal-conditioned recipe: a per-step MLP pi(a_t | s_t, s_t - s_{t-1}, g), trained in RAM
on play and rolled out on both shipped suites (neutral start and play start).

It separates the recipe's questions from the recurrent policies' cost: which state encoding, which goal
relabelling, how much play and how much training make a goal-conditioned learner solve the 18 tasks. The
policies (``gcbc``, ``lmp``) then take the answer. Everything it uses is public API of ``lerobot_play``.

Goals (``--goal``):
- ``hindsight:H``: the state ``k ~ U[1, H]`` steps later in the same episode (capped at its end), one draw
  per frame per epoch (redrawn each batch);
- ``attempt``: each frame of a successful operator attempt (the ``behaviour`` / ``attempt_index`` columns)
  gets the state where that attempt first satisfies its task's predicate; other frames are dropped;
- ``attempt+hindsight:H``: attempt goals where there is one, hindsight goals elsewhere;
- ``segment``: each frame gets the last state of its behaviour segment (any behaviour, success or not: the
  operator's segmentation only, no predicates), when at most ``--max_ahead`` frames away;
- ``event``: the next scene-change peak (``scene_events.py`` beside this script; no annotations).

    python experiments/goal_recipe/probe.py DATASET [DATASET ...] --goal=hindsight:240 --encoding=continuous \
        --steps=20000 --instances=10 --seed=0
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import torch
from scene_events import next_event_goal_rows
from torch import nn

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.envs.playroom.tasks import TASK_NAMES, get_task
from lerobot_play.policies.common.state_encoding import encode_state

STEPS = 240


def load(root: Path) -> dict[str, np.ndarray]:
    """states (N, 19), actions (N, 8), episode (N,), behaviour (N,), attempt (N,) of a play dataset."""
    files = sorted((root / "data").rglob("*.parquet"))
    cols = [F.OBS_STATE, F.OBS_ENV_STATE, F.ACTION, "episode_index", "index", "behaviour", "attempt_index"]
    table = pq.read_table(files[0], columns=cols) if len(files) == 1 else None
    if table is None:
        import pyarrow as pa

        table = pa.concat_tables([pq.read_table(f, columns=cols) for f in files])
    order = np.argsort(table.column("index").to_numpy(), kind="stable")

    def matrix(name: str, width: int) -> np.ndarray:
        flat = table.column(name).combine_chunks().flatten().to_numpy(zero_copy_only=False)
        return flat.reshape(-1, width).astype(np.float64)[order]

    return {
        "states": np.concatenate([matrix(F.OBS_STATE, 8), matrix(F.OBS_ENV_STATE, 11)], axis=1),
        "actions": matrix(F.ACTION, 8),
        "episode": table.column("episode_index").to_numpy()[order],
        "behaviour": np.asarray(table.column("behaviour").to_pylist(), dtype=object)[order],
        "attempt": table.column("attempt_index").to_numpy()[order],
    }


def segment_goal_rows(attempt: np.ndarray, episode: np.ndarray) -> np.ndarray:
    """Per frame, the last row of its behaviour segment (the operator's ``attempt_index``, any behaviour)."""
    change = np.r_[True, (attempt[1:] != attempt[:-1]) | (episode[1:] != episode[:-1])]
    starts = np.flatnonzero(change)
    ends = np.r_[starts[1:], len(attempt)] - 1
    return np.repeat(ends, np.diff(np.r_[starts, len(attempt)]))


def attempt_goal_rows(states: np.ndarray, behaviour: np.ndarray, attempt: np.ndarray, episode: np.ndarray):
    """Per frame, the row where its attempt first satisfies its task's predicate (-1: none)."""
    rows = np.full(len(states), -1)
    change = np.r_[True, (attempt[1:] != attempt[:-1]) | (episode[1:] != episode[:-1])]
    starts = np.flatnonzero(change)
    ends = np.r_[starts[1:], len(states)]
    for s, e in zip(starts, ends, strict=True):
        if behaviour[s] not in TASK_NAMES:
            continue
        predicate, s0 = get_task(behaviour[s]).predicate, SceneState.from_vector(states[s])
        for t in range(s, e):
            if predicate(s0, SceneState.from_vector(states[t])):
                rows[s : t + 1] = t
                break
    return rows


class Probe(nn.Module):
    def __init__(self, in_dim: int, hidden: int, layers: int) -> None:
        super().__init__()
        dims = [in_dim] + [hidden] * layers
        body = []
        for a, b in zip(dims[:-1], dims[1:], strict=True):
            body += [nn.Linear(a, b), nn.ReLU()]
        self.net = nn.Sequential(*body, nn.Linear(hidden, F.ACTION_DIM))

    def forward(self, x):
        return self.net(x)


def features(states: torch.Tensor, encoding: str, mean: torch.Tensor, std: torch.Tensor) -> torch.Tensor:
    if encoding == "continuous":
        return encode_state(states)
    return ((states - mean) / std).clamp(-10, 10)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dataset", type=Path, nargs="+")
    p.add_argument("--goal", default="hindsight:63")
    p.add_argument("--encoding", choices=["raw", "continuous"], default="continuous")
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--hidden", type=int, default=256)
    p.add_argument("--layers", type=int, default=2)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--instances", type=int, default=10)
    p.add_argument("--suites", default="neutral,play")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max_ahead", type=int, default=240)
    p.add_argument(
        "--windows",
        type=int,
        default=0,
        help="batches of this many windows of --window_lengths frames (cut at their goal) instead of --batch i.i.d. frames",
    )
    p.add_argument("--window_lengths", default="32-64", help="MIN-MAX frames of the --windows windows")
    p.add_argument(
        "--action_norm",
        choices=["zscore", "minmax"],
        default="zscore",
        help="the regression target: z-scored actions, or the policies' MIN_MAX scaling to [-1, 1]",
    )
    p.add_argument(
        "--action_noise",
        type=float,
        default=0.0,
        help="acting: add N(0, this) in target units (a policy's sample)",
    )
    p.add_argument("--mix", type=float, default=0.0, help="share of frames given a hindsight goal instead")
    p.add_argument("--out", type=Path, default=None)
    args = p.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)
    parts = [load(r) for r in args.dataset]
    offsets = np.cumsum([0] + [int(d["episode"].max()) + 1 for d in parts[:-1]])
    states = np.concatenate([d["states"] for d in parts])
    actions = np.concatenate([d["actions"] for d in parts])
    episode = np.concatenate([d["episode"] + o for d, o in zip(parts, offsets, strict=True)])
    behaviour = np.concatenate([d["behaviour"] for d in parts])
    attempt = np.concatenate([d["attempt"] + 10**6 * i for i, d in enumerate(parts)])
    n = len(states)
    first = np.r_[True, episode[1:] != episode[:-1]]
    starts = np.flatnonzero(first)
    last = np.repeat(np.r_[starts[1:], n] - 1, np.diff(np.r_[starts, n]))
    prev = np.where(first, np.arange(n), np.arange(n) - 1)
    kind, _, h = args.goal.partition(":")
    horizon = int(h) if h else 0
    if kind.startswith("attempt"):
        att = attempt_goal_rows(states, behaviour, attempt, episode)
    elif kind.startswith("segment"):
        att = segment_goal_rows(attempt, episode)
        att[att - np.arange(n) > args.max_ahead] = -1
    elif kind.startswith("event"):
        att = next_event_goal_rows(states, first, args.max_ahead)
    else:
        att = None
    if att is not None:
        print(
            f"frames with a {kind} goal: {(att >= 0).mean():.3f}, median ahead {np.median((att - np.arange(n))[att >= 0]):.0f}"
        )
    rows = np.arange(n) if kind != "attempt" else np.flatnonzero(att >= 0)
    print(f"{n} frames, {len(rows)} trained on, goal={args.goal}, encoding={args.encoding}", flush=True)

    st = torch.tensor(states, dtype=torch.float32)
    mean, std = st.mean(0), st.std(0) + 1e-6
    enc = features(st, args.encoding, mean, std)
    delta = (enc - enc[torch.as_tensor(prev)]) * 10.0
    act = torch.tensor(actions, dtype=torch.float32)
    if args.action_norm == "zscore":
        a_mean, a_std = act.mean(0), act.std(0) + 1e-8
    else:
        low, high = act.min(0).values, act.max(0).values
        a_mean, a_std = (high + low) / 2, (high - low).clamp_min(1e-8) / 2
    y_all = (act - a_mean) / a_std
    model = Probe(3 * enc.shape[1], args.hidden, args.layers)
    opt = torch.optim.Adam(model.parameters(), args.lr)
    gen = torch.Generator().manual_seed(args.seed)
    rows_t, last_t = torch.as_tensor(rows), torch.as_tensor(last)
    att_t = torch.as_tensor(att) if att is not None else None
    t0 = time.perf_counter()
    for step in range(1, args.steps + 1):
        if args.windows:  # the policies' batches: whole windows from a few starts, cut at their goal
            starts = rows_t[torch.randint(0, len(rows_t), (args.windows,), generator=gen)]
            shortest, longest = (int(v) for v in args.window_lengths.split("-"))
            lengths = torch.randint(shortest, longest + 1, starts.shape, generator=gen)
            ends = torch.minimum(starts + lengths - 1, last_t[starts])
            if att_t is not None:
                ends = torch.where(att_t[starts] >= 0, torch.minimum(ends, att_t[starts]), ends)
            idx = torch.cat([torch.arange(int(a), int(b) + 1) for a, b in zip(starts, ends, strict=True)])
        else:
            idx = rows_t[torch.randint(0, len(rows_t), (args.batch,), generator=gen)]
        goal = idx.clone()
        if horizon:
            k = torch.randint(1, horizon + 1, idx.shape, generator=gen)
            goal = torch.minimum(idx + k, last_t[idx])
        if att_t is not None:
            use = att_t[idx] >= 0
            if args.mix > 0:
                use &= torch.rand(idx.shape, generator=gen) >= args.mix
            goal = torch.where(use, att_t[idx], goal)
        x = torch.cat([enc[idx], delta[idx], enc[goal]], dim=1)
        loss = ((model(x) - y_all[idx]) ** 2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
        if step % 5000 == 0 or step == args.steps:
            print(f"step {step}: loss {loss.item():.4f} ({time.perf_counter() - t0:.0f} s)", flush=True)
    model.eval()

    def act_fn(obs, g_enc, previous):
        s = torch.tensor(
            np.concatenate([obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]]), dtype=torch.float32
        )
        e = features(s, args.encoding, mean, std)
        d = torch.zeros_like(e) if previous[0] is None else (e - previous[0]) * 10.0
        previous[0] = e
        with torch.no_grad():
            y = model(torch.cat([e, d, g_enc]))
            if args.action_noise > 0:
                y = y + args.action_noise * torch.randn_like(y)
            a = y * a_std + a_mean
        return np.clip(a.numpy(), F.ACTION_LOW, F.ACTION_HIGH).astype(np.float32)

    results = {"args": {k: str(v) for k, v in vars(args).items()}}
    suites = {"neutral": load_suite(), "play": load_suite("play_v1")}
    for name in args.suites.split(","):
        suite, cells, total, count = suites[name], {}, 0, 0
        for task in TASK_NAMES:
            wins = 0
            for inst in suite[task][: args.instances]:
                env = PlayroomEnv(task=task, instances=[inst], max_episode_steps=STEPS, render_mode=None)
                obs, _ = env.reset(seed=0)
                g = features(torch.tensor(inst.goal, dtype=torch.float32), args.encoding, mean, std)
                previous = [None]
                for _ in range(STEPS):
                    obs, _, term, trunc, info = env.step(act_fn(obs, g, previous))
                    if info["is_success"]:
                        wins += 1
                        break
                    if term or trunc:
                        break
                env.close()
                count += 1
            cells[task] = wins
            total += wins
        results[name] = {"per_task": cells, "success": total, "n": count}
        print(
            f"[{name}] {total}/{count} = {100 * total / count:.1f} %  "
            + " ".join(f"{t}:{w}" for t, w in cells.items()),
            flush=True,
        )
    if args.out:
        args.out.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
