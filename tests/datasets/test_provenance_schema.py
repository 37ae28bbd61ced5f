"""The provenance columns are part of the shared schema, and the writer uses exactly that schema."""

from __future__ import annotations

from lerobot_play.datasets import features as F
from lerobot_play.datasets.provenance import OBS_CONVENTION_VERSION_KEY, PREDICATE_VERSION_KEY
from lerobot_play.datasets.writer import play_features
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION


def test_provenance_columns_are_in_the_schema_on_request():
    bare = F.dataset_features()
    full = F.dataset_features(provenance=True)
    assert F.EPISODE_SEED_KEY not in bare and F.PRODUCER_KEY not in bare
    assert full[F.EPISODE_SEED_KEY] == {"dtype": "int64", "shape": (1,), "names": None}
    assert full[F.PRODUCER_KEY] == {"dtype": "string", "shape": (1,), "names": None}
    assert full[F.BEHAVIOUR_KEY] == {"dtype": "string", "shape": (1,), "names": None}
    assert full[F.ATTEMPT_INDEX_KEY] == {"dtype": "int64", "shape": (1,), "names": None}
    assert set(full) - set(bare) == {F.EPISODE_SEED_KEY, F.PRODUCER_KEY, F.BEHAVIOUR_KEY, F.ATTEMPT_INDEX_KEY}


def test_writer_features_are_the_schema_plus_the_predicate_and_convention_stamps():
    written = play_features(("front",), (64, 64))
    columns = {key: {k: v for k, v in ft.items() if k != "info"} for key, ft in written.items()}
    assert columns == F.dataset_features(("front",), (64, 64), provenance=True, block_rotation=True)
    assert written[F.PRODUCER_KEY]["info"] == {
        PREDICATE_VERSION_KEY: PREDICATE_VERSION,
        OBS_CONVENTION_VERSION_KEY: F.OBS_CONVENTION_VERSION,
    }
