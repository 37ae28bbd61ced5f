"""Fixtures of the hub tests: real tiny LeRobot folders, the loopback Hub, olah, and the client worker.

- ``tiny_dataset`` / ``tiny_checkpoint``: a LeRobotDataset v3 made with ``LeRobotDataset.create`` and the
  project schema, and a stock ACT checkpoint (``save_pretrained`` of a tiny model, stock processors,
  ``train_config.json``), both written in this session.
- ``fake_hub``: :class:`fake_hub_server.FakeHubServer` (push half; a test double).
- ``olah``: the real olah mirror (read-only, offline) from its own virtualenv ``<repo>/.venv-olah``, created
  from nothing on first use (``python3.12 -m venv`` + ``pip install olah==0.5.4``), serving plain git
  repos under ``mirrors/datasets/...`` and ``mirrors/models/...`` (pull half).
- ``hub_client``: one spawned worker with ``HF_HUB_OFFLINE=0`` running the real ``huggingface_hub``
  (see ``hub_worker.py``); its proxy variables point at ``tripwire``, so any request to a non-loopback host
  (huggingface.co included) is caught and recorded.
"""

from __future__ import annotations

import multiprocessing
import os
import subprocess
import time
import urllib.request
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import hub_worker
import numpy as np
import pytest
from fake_hub_server import FakeHubServer
from hub_testlib import (
    CLIENT_TIMEOUT_S,
    DATASET_REPO,
    MODEL_REPO,
    N_EPISODES,
    N_FRAMES,
    client_env,
    ensure_olah,
    free_port,
    make_git_mirror,
)


# ----- real tiny LeRobot folders -----
@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory) -> Path:
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from lerobot_play.datasets import features as F

    root = tmp_path_factory.mktemp("hub_src") / "tiny-play"
    ds = LeRobotDataset.create(
        DATASET_REPO,
        fps=F.FPS,
        features=F.dataset_features(),
        root=root,
        robot_type="playroom",
        use_videos=False,
    )
    rng = np.random.default_rng(0)
    for episode in range(N_EPISODES):
        for _ in range(N_FRAMES):
            ds.add_frame(
                {
                    F.OBS_STATE: rng.uniform(F.STATE_LOW, F.STATE_HIGH).astype(np.float32),
                    F.OBS_ENV_STATE: rng.uniform(F.ENV_LOW, F.ENV_HIGH).astype(np.float32),
                    F.ACTION: rng.uniform(F.ACTION_LOW, F.ACTION_HIGH).astype(np.float32),
                    F.SOURCE_KEY: F.SOURCES[episode % len(F.SOURCES)],
                    "task": "play",
                }
            )
        ds.save_episode()
    ds.finalize()
    return root


@pytest.fixture(scope="session")
def tiny_checkpoint(tmp_path_factory) -> Path:
    """``<dir>/pretrained_model`` as lerobot-train writes it, for a tiny stock ACT policy."""
    import torch
    from lerobot.configs.default import DatasetConfig
    from lerobot.configs.train import TrainPipelineConfig
    from lerobot.configs.types import FeatureType, PolicyFeature
    from lerobot.policies.act.configuration_act import ACTConfig
    from lerobot.policies.act.modeling_act import ACTPolicy
    from lerobot.policies.factory import make_pre_post_processors

    from lerobot_play.datasets import features as F

    dims = {F.OBS_STATE: F.STATE_DIM, F.OBS_ENV_STATE: F.ENV_DIM, F.ACTION: F.ACTION_DIM}
    cfg = ACTConfig(
        input_features={
            F.OBS_STATE: PolicyFeature(FeatureType.STATE, (F.STATE_DIM,)),
            F.OBS_ENV_STATE: PolicyFeature(FeatureType.ENV, (F.ENV_DIM,)),
        },
        output_features={F.ACTION: PolicyFeature(FeatureType.ACTION, (F.ACTION_DIM,))},
        dim_model=32, n_heads=2, dim_feedforward=64, n_encoder_layers=1, n_decoder_layers=1,
        chunk_size=4, n_action_steps=4, use_vae=False, pretrained_backbone_weights=None,
        device="cpu", push_to_hub=False,
    )  # fmt: skip
    torch.manual_seed(0)
    out = tmp_path_factory.mktemp("hub_ckpt") / "checkpoints" / "last" / "pretrained_model"
    ACTPolicy(cfg).save_pretrained(out)
    stats = {
        k: {"mean": torch.zeros(n), "std": torch.ones(n), "min": -torch.ones(n), "max": torch.ones(n)}
        for k, n in dims.items()
    }
    pre, post = make_pre_post_processors(cfg, dataset_stats=stats)
    pre.save_pretrained(out)
    post.save_pretrained(out)
    train = TrainPipelineConfig(
        dataset=DatasetConfig(repo_id=DATASET_REPO), policy=cfg, steps=4, batch_size=2
    )
    train._save_pretrained(out)
    return out


# ----- servers -----
@pytest.fixture(scope="session")
def tripwire():
    """A server used as HTTP(S) proxy by the client: it must never see a request."""
    with FakeHubServer() as server:
        yield server


@pytest.fixture
def no_outside_requests(tripwire):
    """Fail the test if the client tried to reach any non-loopback host during it."""
    before = len(tripwire.requests)
    yield
    assert tripwire.requests[before:] == [], "the client tried to reach a non-loopback host"


@pytest.fixture
def fake_hub(no_outside_requests):
    with FakeHubServer() as server:
        yield server
    host = server.url.removeprefix("http://")
    assert {h for _, h, _ in server.requests} <= {host}, "a request carried a non-loopback Host"


# ----- the client worker -----
class HubClient:
    """Calls functions of ``hub_worker`` in the worker process."""

    def __init__(self, pool: ProcessPoolExecutor):
        self._pool = pool

    def __getattr__(self, name: str):
        fn = getattr(hub_worker, name)
        return lambda **kwargs: self._pool.submit(fn, **kwargs).result(timeout=CLIENT_TIMEOUT_S)


@pytest.fixture(scope="session")
def hub_client(tripwire):
    context = multiprocessing.get_context("spawn")
    env = client_env(tripwire.url)
    with ProcessPoolExecutor(1, mp_context=context, initializer=hub_worker.init, initargs=(env,)) as pool:
        pool.submit(hub_worker.warm_up)  # imports overlap with the fixtures built in this process
        yield HubClient(pool)


# ----- olah -----
@pytest.fixture(scope="session")
def olah(tmp_path_factory, tiny_dataset, tiny_checkpoint):
    """A running olah (offline) serving the tiny dataset and checkpoint; yields a dict of facts."""
    cli = ensure_olah()
    base = tmp_path_factory.mktemp("olah")
    commits = {
        "dataset": make_git_mirror(tiny_dataset, base / "mirrors" / "datasets" / DATASET_REPO, "v3.0"),
        "model": make_git_mirror(tiny_checkpoint, base / "mirrors" / "models" / MODEL_REPO, "v0.1"),
    }
    port = free_port()
    netloc = f"127.0.0.1:{port}"
    (base / "olah.toml").write_text(
        "[basic]\n"
        f'host = "127.0.0.1"\nport = {port}\nrepos-path = "{base / "repos"}"\n'
        f'mirror-scheme = "http"\nmirror-netloc = "{netloc}"\nmirror-lfs-netloc = "{netloc}"\n'
        f'mirrors-path = ["{base / "mirrors"}"]\n'
        "[accessibility]\noffline = true\n"
    )
    log = (base / "olah.log").open("w")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("HF_", "HTTP", "ALL_PROXY"))}
    proc = subprocess.Popen(
        [str(cli), "-c", "olah.toml"], cwd=base, stdout=log, stderr=subprocess.STDOUT, env=env
    )
    url = f"http://{netloc}"
    no_proxy = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with no_proxy.open(f"{url}/api/datasets/{DATASET_REPO}/revision/main", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"olah did not start: {(base / 'olah.log').read_text()[-2000:]}")
            time.sleep(0.2)
        yield {"url": url, "commits": commits, "dataset": tiny_dataset, "checkpoint": tiny_checkpoint}
    finally:
        proc.terminate()
        proc.wait(timeout=10)
        log.close()
