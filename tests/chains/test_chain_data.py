"""The shipped chains: counts, versions, prefixes, and every subtask's predicate false at its sub-start and
true at its sub-goal (what the scripted solvers physically produced)."""

import numpy as np
import pytest

from lerobot_play.envs.playroom import config
from lerobot_play.envs.playroom.chains import (
    CHAIN_LENGTHS,
    MAX_CHAIN_LENGTH,
    ChainInstance,
    chain_paths,
    load_chains,
)
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION, get_task

MIN_CHAINS_PER_LENGTH = 20


def test_config_mirrors_the_chain_lengths_and_ids():
    assert config.CHAIN_LENGTHS == CHAIN_LENGTHS
    assert config.ALL_TASK_NAMES[18:] == ("chain_2", "chain_3", "chain_4", "chain_5")


def test_shipped_file_is_small_and_versioned():
    npz, manifest = chain_paths()
    assert npz.stat().st_size < 200_000 and manifest.is_file()
    assert load_chains(MAX_CHAIN_LENGTH)[0].predicate_version == PREDICATE_VERSION


@pytest.mark.parametrize("length", CHAIN_LENGTHS)
def test_chains_of_each_length_are_prefixes_with_distinct_tasks(length):
    chains, full = load_chains(length), load_chains(MAX_CHAIN_LENGTH)
    assert len(chains) >= MIN_CHAINS_PER_LENGTH
    for chain, parent in zip(chains, full, strict=True):
        assert len(chain) == length and chain.tasks == parent.tasks[:length]
        assert len(set(chain.tasks)) == length
        np.testing.assert_array_equal(chain.goals, parent.goals[:length])


def test_every_subtask_predicate_is_false_at_its_sub_start_and_true_at_its_goal():
    for chain in load_chains(MAX_CHAIN_LENGTH):
        for task, sub_start, goal in zip(chain.tasks, chain.sub_starts(), chain.goals, strict=True):
            start = SceneState.from_vector(sub_start)
            predicate = get_task(task).predicate
            assert not predicate(start, start), (chain.meta["seed"], task)
            assert predicate(start, SceneState.from_vector(goal)), (chain.meta["seed"], task)


def test_bad_input_names_the_field():
    chain = load_chains(2)[0]
    with pytest.raises(ValueError, match="length: expected 1..5, got 6"):
        load_chains(6)
    with pytest.raises(ValueError, match="length: expected 1..2, got 3"):
        chain.prefix(3)
    with pytest.raises(ValueError, match="goals: expected shape"):
        ChainInstance(
            physics_state=chain.physics_state,
            start_obs=chain.start_obs,
            tasks=chain.tasks,
            goals=chain.goals[:1],
            predicate_version=PREDICATE_VERSION,
        )
    with pytest.raises(FileNotFoundError, match="no chains 'v0'"):
        load_chains(2, version="v0")
