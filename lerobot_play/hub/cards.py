"""Stock LeRobot repo cards (``README.md``), built without ``RepoCard.validate()``.

``LeRobotDataset.push_to_hub`` and ``PreTrainedPolicy.generate_model_card`` both call
``RepoCard.validate()``, which in ``huggingface_hub`` 1.x posts to a hard-coded
``https://huggingface.co/api/validate-yaml``: behind a firewall, or with a mirror, that call fails (or leaks
the card to the public Hub). Here the cards are built from the same LeRobot templates and card data, and
validation is left to the commit itself: ``HfApi(endpoint=...).create_commit`` posts any ``README.md`` it
carries to ``<endpoint>/api/validate-yaml``, i.e. to the configured endpoint.
"""

from __future__ import annotations

import json
from importlib.resources import files
from pathlib import Path


def dataset_card(folder: Path, repo_id: str, license: str | None, tags: list[str] | None) -> str:  # noqa: A002
    """The card stock ``LeRobotDataset.push_to_hub`` writes, for the dataset at ``folder``.

    Loading the metadata with stock ``LeRobotDatasetMetadata`` also proves the folder is readable by
    LeRobot before anything is uploaded.
    """
    from lerobot.datasets.dataset_metadata import LeRobotDatasetMetadata
    from lerobot.datasets.utils import create_lerobot_dataset_card

    meta = LeRobotDatasetMetadata(repo_id, root=folder)
    card = create_lerobot_dataset_card(tags=tags, dataset_info=meta.info, license=license, repo_id=repo_id)
    return str(card)


def model_card(folder: Path, repo_id: str, license: str | None, tags: list[str] | None) -> str:  # noqa: A002
    """The card stock ``PreTrainedPolicy.push_model_to_hub`` writes, from a checkpoint's json files.

    Uses ``config.json`` (policy type, input/output features) and, when present, ``train_config.json``
    (steps, batch size, seed, optimizer, dataset repo id), with LeRobot's own model-card template.
    """
    from huggingface_hub import ModelCard, ModelCardData
    from lerobot import __version__ as lerobot_version
    from lerobot.configs.types import FeatureType, PolicyFeature

    config = json.loads((folder / "config.json").read_text())
    train_path = folder / "train_config.json"
    train = json.loads(train_path.read_text()) if train_path.is_file() else None
    policy_type = config["type"]

    def features(key: str) -> dict:
        raw = config.get(key) or {}
        return {name: PolicyFeature(FeatureType(f["type"]), tuple(f["shape"])) for name, f in raw.items()}

    training, dataset_repo_id = None, None
    if train is not None:
        optimizer = train.get("optimizer") or {}
        training = {
            "steps": train.get("steps"),
            "batch_size": train.get("batch_size"),
            "seed": train.get("seed"),
            "optimizer": optimizer.get("type"),
            "lr": optimizer.get("lr"),
            "lerobot_version": lerobot_version,
        }
        dataset_repo_id = (train.get("dataset") or {}).get("repo_id")
    card_data = ModelCardData(
        license=license or config.get("license") or "apache-2.0",
        library_name="lerobot",
        pipeline_tag="robotics",
        tags=sorted(set(tags or config.get("tags") or []).union({"robotics", "lerobot", policy_type})),
        model_name=policy_type,
        datasets=dataset_repo_id,
    )
    template = (
        files("lerobot.templates").joinpath("lerobot_modelcard_template.md").read_text(encoding="utf-8")
    )
    card = ModelCard.from_template(
        card_data,
        template_str=template,
        training=training,
        input_features=features("input_features"),
        output_features=features("output_features"),
        dataset=None,
        robot_type=None,
        cameras=[],
        policy_repo_id=repo_id,
        base_model=None,
    )
    return str(card)
